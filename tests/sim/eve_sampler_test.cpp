#include "sim/eve_sampler.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

TEST(EveSamplerTest, DrawsStayInTheDiskAndDependOnlyOnSeedAndTrial) {
  const Scenario s = PaperScenario();
  const EveSampler a(s, {}, 7), b(s, {}, 7), c(s, {}, 8);
  const Eigen::Vector2d nominal = s.eve.nominal_position_m.head<2>();
  for (std::uint64_t i = 0; i < 2000; ++i) {
    const Eigen::Vector2d p = a.TruePosition(i);
    EXPECT_LE((p - nominal).norm(), s.eve.radius_m * (1 + 1e-15));
    EXPECT_EQ(p, b.TruePosition(i));  // another sampler, same seed: same draw
    EXPECT_LE((a.Estimate(i, p) - p).norm(), s.eve.radius_m * (1 + 1e-15));
  }
  // Order does not matter: trial 1999 first gives the same point.
  EXPECT_EQ(EveSampler(s, {}, 7).TruePosition(1999), a.TruePosition(1999));
  EXPECT_NE(a.TruePosition(0), c.TruePosition(0));
  EXPECT_NE(a.TruePosition(0), a.TruePosition(1));
}

// Sample mean and its 95% confidence half-width.
struct MeanCi {
  double mean, half;
};
template <typename F>
MeanCi Estimate(int n, F&& f) {
  double sum = 0.0, sq = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = f(i);
    sum += v;
    sq += v * v;
  }
  const double mean = sum / n, var = (sq - n * mean * mean) / (n - 1);
  return {mean, 1.959963984540054 * std::sqrt(var / n)};
}

TEST(EveSamplerTest, UniformDiskMomentsMatchTheirClosedForms) {
  // Uniform over a disk of radius eps: E[r^2] = eps^2 / 2, E[x - x0] = 0.
  // With 20000 draws each closed form must lie inside the sample's 95%
  // confidence interval (a fixed seed: the check is deterministic; it
  // would fail for r = eps U instead of eps sqrt(U), whose E[r^2] is eps^2 / 3).
  const Scenario s = PaperScenario();
  const EveSampler a(s, {}, 1);
  const Eigen::Vector2d c = s.eve.nominal_position_m.head<2>();
  const double eps = s.eve.radius_m;
  const MeanCi r2 = Estimate(20000, [&](int i) { return (a.TruePosition(i) - c).squaredNorm(); });
  EXPECT_NEAR(r2.mean, eps * eps / 2, r2.half) << r2.mean;
  EXPECT_LT(r2.half, eps * eps / 2 - eps * eps / 3);  // tight enough to tell the two apart
  const MeanCi dx = Estimate(20000, [&](int i) { return a.TruePosition(i).x() - c.x(); });
  EXPECT_NEAR(dx.mean, 0.0, dx.half);
}

TEST(EveSamplerTest, TruncatedGaussianHasTheTruncatedSecondMoment) {
  // 2-D Gaussian, sigma per axis, truncated to r <= eps: r^2 / (2 sigma^2) is
  // exponential truncated at a = eps^2 / (2 sigma^2), so
  // E[r^2] = 2 sigma^2 (1 - (1 + a) e^-a) / (1 - e^-a).
  const Scenario s = PaperScenario();
  EveDistribution g;
  g.kind = EveDistribution::Kind::kGaussian;
  g.sigma_m = 30.0;
  const EveSampler a(s, g, 3);
  const Eigen::Vector2d c = s.eve.nominal_position_m.head<2>();
  const double t = s.eve.radius_m * s.eve.radius_m / (2 * g.sigma_m * g.sigma_m);
  const double want = 2 * g.sigma_m * g.sigma_m * (1 - (1 + t) * std::exp(-t)) / (1 - std::exp(-t));
  const MeanCi r2 = Estimate(20000, [&](int i) {
    const double d2 = (a.TruePosition(i) - c).squaredNorm();
    EXPECT_LE(d2, s.eve.radius_m * s.eve.radius_m);
    return d2;
  });
  EXPECT_NEAR(r2.mean, want, r2.half) << r2.mean << " vs " << want;
  g.sigma_m = 0.0;
  EXPECT_THROW(EveSampler(s, g, 1), std::invalid_argument);
}

}  // namespace
}  // namespace uavsec
