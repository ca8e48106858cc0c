#include "sim/monte_carlo_summary.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "models/scenario.hpp"
#include "sim/eve_sampler.hpp"

namespace uavsec {
namespace {

TEST(MonteCarloSummaryTest, SummaryConfidenceIntervalHoldsAClosedFormMean) {
  // Trials whose "SEE" is r^2 of a uniform draw over the disk: the closed
  // form E[r^2] = eps^2 / 2 must lie in Summarize's own 95% interval, and
  // the percentiles of r^2 / eps^2 ~ U(0, 1) must be near 0.05, 0.5, 0.95.
  const Scenario s = PaperScenario();
  const EveSampler sampler(s, {}, 11);
  const Eigen::Vector2d c = s.eve.nominal_position_m.head<2>();
  const double eps2 = s.eve.radius_m * s.eve.radius_m;
  std::vector<Trial> trials;
  for (int i = 0; i < 20000; ++i) {
    Trial t;
    t.index = i;
    t.eve_m = sampler.TruePosition(i);
    const double r2 = (t.eve_m - c).squaredNorm();
    t.scores.push_back({true, r2, r2, 0});
    trials.push_back(t);
  }
  const PlannerStatistics st = Summarize({"r2"}, trials, 40)[0];
  EXPECT_LE(st.ci95_low_see, eps2 / 2);
  EXPECT_GE(st.ci95_high_see, eps2 / 2);
  EXPECT_LT(st.ci95_high_see - st.ci95_low_see, 0.02 * eps2);  // 20000 draws: a narrow interval
  EXPECT_NEAR(st.p5_see / eps2, 0.05, 0.01);
  EXPECT_NEAR(st.p50_see / eps2, 0.50, 0.01);
  EXPECT_NEAR(st.p95_see / eps2, 0.95, 0.01);
  EXPECT_EQ(st.outage_mission_probability, 0.0);
  // A planner that failed everywhere has no statistics, not zeros.
  for (Trial& t : trials) t.scores[0].ok = false;
  const PlannerStatistics none = Summarize({"r2"}, trials, 40)[0];
  EXPECT_EQ(none.trials, 0);
  EXPECT_EQ(none.failed_trials, 20000);
  EXPECT_TRUE(std::isnan(none.mean_see));
}

// The streaming summary against the statistics computed from every value in
// memory (sorted, numpy's type-7 percentiles, the CDF vertices of
// plot_compare.py's cdf_vertices), and the same to the bit whether its sorts
// spilled to disk (a 7-value buffer: hundreds of runs) or not.
TEST(MonteCarloSummaryTest, StreamingSummaryIsTheInMemoryOneWhateverTheSortBuffer) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Trial> trials;
  for (int i = 0; i < 5003; ++i) {
    Trial t;
    t.index = i;
    t.eve_m = {u(rng), u(rng)};
    const double see = i % 97 == 0 ? 0.0 : u(rng);  // ties at zero, as outages make
    t.scores.push_back({true, see, 40.0 * see, static_cast<int>(see * 10)});
    t.scores.push_back({i % 5 != 0, u(rng), u(rng), 0});  // every fifth trial failed
    trials.push_back(t);
  }
  auto summarize = [&](std::size_t buffer) {
    MonteCarloSummary m({"a", "b"}, 40, buffer);
    for (const Trial& t : trials) m.Add(t);
    return m.Finish();
  };
  const auto big = summarize(std::size_t{1} << 16), small = summarize(7);
  for (int k = 0; k < 2; ++k) {
    std::vector<double> see, secrecy;
    double sum = 0.0;
    for (const Trial& t : trials) {
      if (!t.scores[k].ok) continue;
      see.push_back(t.scores[k].see_bit_per_hz_per_j);
      secrecy.push_back(t.scores[k].secrecy_bit_per_hz);
      sum += see.back();
    }
    std::sort(see.begin(), see.end());
    std::sort(secrecy.begin(), secrecy.end());
    const double n = static_cast<double>(see.size());
    auto type7 = [](const std::vector<double>& v, double p) {
      const double h = (static_cast<double>(v.size()) - 1.0) * p;
      const std::size_t lo = static_cast<std::size_t>(std::floor(h));
      const std::size_t hi = std::min(lo + 1, v.size() - 1);
      return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
    };
    const PlannerStatistics& s = big[k];
    EXPECT_EQ(s.trials, static_cast<std::int64_t>(see.size()));
    EXPECT_EQ(s.failed_trials, k == 0 ? 0 : 1001);
    EXPECT_EQ(s.mean_see, sum / n);
    double ss = 0.0;
    for (double v : see) ss += (v - s.mean_see) * (v - s.mean_see);
    EXPECT_NEAR(s.sd_see, std::sqrt(ss / (n - 1.0)), 1e-15);
    EXPECT_EQ(s.p5_see, type7(see, 0.05));
    EXPECT_EQ(s.p50_see, type7(see, 0.50));
    EXPECT_EQ(s.p95_see, type7(see, 0.95));
    EXPECT_EQ(s.p5_secrecy, type7(secrecy, 0.05));
    EXPECT_EQ(s.p95_secrecy, type7(secrecy, 0.95));
    // cdf_vertices: above 1000 values, level j/1000 at the ceil(j n / 1000)-th smallest.
    ASSERT_EQ(s.cdf_see.size(), 1001u);
    EXPECT_EQ(s.cdf_see[0], see[0]);
    EXPECT_EQ(s.cdf_fraction[0], 0.0);
    for (int j = 1; j <= 1000; ++j) {
      const std::size_t kth = static_cast<std::size_t>(std::ceil(j * n / 1000.0 - 1e-9));
      ASSERT_EQ(s.cdf_see[j], see[kth - 1]) << j;
      ASSERT_EQ(s.cdf_fraction[j], static_cast<double>(kth) / n) << j;
    }
    EXPECT_EQ(s.cdf_fraction.back(), 1.0);
    // Spilled or not: the same bits.
    const PlannerStatistics& t = small[k];
    EXPECT_EQ(t.mean_see, s.mean_see);
    EXPECT_EQ(t.sd_see, s.sd_see);
    EXPECT_EQ(t.p50_see, s.p50_see);
    EXPECT_EQ(t.p50_secrecy, s.p50_secrecy);
    EXPECT_EQ(t.cdf_see, s.cdf_see);
    EXPECT_EQ(t.worst_trial, s.worst_trial);
  }
  // Up to 1000 values every one is a vertex, after the (v[0], 0) start.
  EXPECT_EQ(CdfPositions(3), (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(CdfPositions(1000).size(), 1000u);
  const std::vector<std::int64_t> p = CdfPositions(1001);
  ASSERT_EQ(p.size(), 1000u);
  EXPECT_EQ(p.front(), 1);  // ceil(1001 / 1000) = 2: the 2nd smallest
  EXPECT_EQ(p.back(), 1000);
}

}  // namespace
}  // namespace uavsec
