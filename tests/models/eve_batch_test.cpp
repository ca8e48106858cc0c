#include "models/eve_batch.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include "models/rates.hpp"

namespace uavsec {
namespace {

double RelativeError(double got, double want) {
  return std::abs(got - want) / std::max(std::abs(want), 1e-300);
}

// The bar of relative agreement for a value |g^H w|^2 with sum_k |w_k| = l1.
double Tolerance(double l1, double gain_sq) {
  const double kappa = l1 * l1 / std::max(gain_sq, 1e-300);
  return std::max(1e-12, 1e-15 * std::sqrt(kappa));
}

struct RandomSlot {
  SlotState state;
  std::vector<double> x, y;
};

// A random slot (UAV anywhere over the area at 20 - 120 m, any panel
// attitude, a random beam; every fifth beam steered to have an exact null
// toward one of the points, where the jamming cancels) and n random ground
// points around the eve's disk, some far away.
RandomSlot MakeSlot(const SlotScorer& scorer, std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g;
  RandomSlot r;
  const Eigen::Vector3d q(150 + 200 * u(rng), 100 + 200 * u(rng), 70 + 50 * u(rng));
  const Eigen::Vector3d phi(M_PI * u(rng), 0.5 * M_PI * u(rng), M_PI * u(rng));
  const int k = scorer.ma_array().size();
  Eigen::VectorXcd w(k);
  for (auto& c : w) c = {g(rng), g(rng)};
  for (int i = 0; i < n; ++i) {
    const double spread = i % 7 == 0 ? 2000.0 : 120.0;
    r.x.push_back(scorer.scenario().eve.nominal_position_m.x() + spread * u(rng));
    r.y.push_back(scorer.scenario().eve.nominal_position_m.y() + spread * u(rng));
  }
  r.state = scorer.PrepareSlot(q, phi, w);
  if (std::uniform_int_distribution<int>(0, 4)(rng) == 0) {
    // Remove the beam's component along the response toward point 0.
    const Eigen::Vector3d to(r.x[0] - q.x(), r.y[0] - q.y(), -q.z());
    const Eigen::Vector3d dir = to.normalized();
    const Eigen::VectorXcd resp =
        scorer.ma_array().Response(r.state.x_axis_W.dot(dir), r.state.y_axis_W.dot(dir));
    w -= resp * (resp.dot(w) / resp.squaredNorm());
    r.state = scorer.PrepareSlot(q, phi, w);
  }
  return r;
}

// The scalar SlotScorer is the reference; every instruction set Highway
// compiled and this CPU runs is held to it (not only the one dispatched).
void ExpectBatchMatchesScalar(const Scenario& scenario, int slots, int points_per_slot) {
  const World world = MakeWorld(scenario);
  const SlotScorer scorer(world);
  std::mt19937 rng(7);
  double worst_signal = 0.0, worst_sinr = 0.0, worst_rate = 0.0;  // in units of the bar
  for (int t = 0; t < slots; ++t) {
    // Batch sizes that are not multiples of any vector width, and 1.
    const int n = t % 5 == 0 ? 1 : points_per_slot + t % 13;
    const RandomSlot r = MakeSlot(scorer, rng, n);
    std::vector<double> s(n), j(n), sum(n, 0.0), outage(n, 0.0);
    EveSignalsBatch(scorer, r.x.data(), r.y.data(), n, s.data());
    JammingPowersBatch(scorer, r.state, r.x.data(), r.y.data(), n, j.data());
    const double rate_user = scorer.UserRate_bps_per_hz(r.state);
    AddSecrecyRates(rate_user, scorer.noise_eve_w(), s.data(), j.data(), n, sum.data(), outage.data());
    for (int i = 0; i < n; ++i) {
      const double s_ref = scorer.EveSignal_w(r.x[i], r.y[i]);
      const double j_ref = scorer.JammingAt(r.state, r.x[i], r.y[i]).power_w;
      // 1e-12 relative, except in a deep null of a pattern: the sum
      // g^H w then cancels and no evaluation (the scalar one no more than
      // this) keeps relative accuracy. A value kappa = (sum |w_k|)^2 /
      // |g^H w|^2 below the pattern's peak has a relative condition of
      // ~1e-16 sqrt(kappa): up to 60 dB (kappa 1e6) the bar is 1e-12 flat,
      // beyond it 1e-15 sqrt(kappa).
      const Eigen::Vector3d from_bs = Eigen::Vector3d(r.x[i], r.y[i], 0) - scenario.base_station.position_m;
      const double bs_gain =
          std::norm(scorer.bs_array().Gain(from_bs.x() / from_bs.norm(), 0, scorer.bs_beam().data()));
      const double jam_gain = std::norm(scorer.JammingAt(r.state, r.x[i], r.y[i]).array_gain);
      const double tol_s = Tolerance(scorer.bs_beam().cwiseAbs().sum(), bs_gain);
      const double tol_j = Tolerance(r.state.w_J.cwiseAbs().sum(), jam_gain);
      worst_signal = std::max(worst_signal, RelativeError(s[i], s_ref) / tol_s);
      const double sinr_ref = scorer.EveSinrFrom(s_ref, j_ref);
      const double sinr = scorer.EveSinrFrom(s[i], j[i]);
      // The jamming's error enters the SINR in the share j / (j + noise).
      worst_sinr = std::max(worst_sinr, RelativeError(sinr, sinr_ref) / (tol_s + tol_j));
      const double r_sec_ref =
          SecrecyRate_bps_per_hz(rate_user, Rate_bps_per_hz(sinr_ref));
      // The secrecy rate is a difference: its error is relative to the rates.
      worst_rate = std::max(worst_rate, std::abs(sum[i] - r_sec_ref) / std::max(rate_user, 1e-300));
      EXPECT_EQ(outage[i], r_sec_ref == 0.0 ? 1.0 : 0.0) << "slot " << t << " point " << i;
    }
  }
  EXPECT_LE(worst_signal, 1.0);
  EXPECT_LE(worst_sinr, 1.0);
  EXPECT_LE(worst_rate, 1e-12);
  std::cout << "[ " << EveBatchInstructionSet() << " ] largest error / bar: signal " << worst_signal << ", SINR "
            << worst_sinr << "; secrecy rate " << worst_rate << " relative to r_u\n";
}

class EveBatchTest : public ::testing::TestWithParam<std::int64_t> {
 protected:
  void SetUp() override { hwy::SetSupportedTargetsForTest(GetParam()); }
  void TearDown() override { hwy::SetSupportedTargetsForTest(0); }
};

TEST_P(EveBatchTest, OpenGroundMatchesTheScalarScorer) {
  for (const int size : {2, 4, 8}) {
    Scenario s = PaperScenario();
    s.jammer.nx = s.jammer.ny = size;
    ExpectBatchMatchesScalar(s, 200, 37);
  }
}

TEST_P(EveBatchTest, NonSquareArraysAndAnotherPathLoss) {
  Scenario s = PaperScenario();
  s.jammer.nx = 3;
  s.jammer.ny = 5;
  s.path_loss.jammer_eve = 3.3;
  s.path_loss.bs_eve = 2.2;
  s.base_station.num_antennas = 7;
  ExpectBatchMatchesScalar(s, 200, 29);
}

TEST_P(EveBatchTest, CityMapFactorsAreApplied) {
  Scenario s = PaperScenario();
  s.environment.boxes = {{{105, 135}, {120, 160}, 25.0}, {{130, 35}, {190, 48}, 30.0}};
  ExpectBatchMatchesScalar(s, 60, 41);
}

TEST_P(EveBatchTest, APointsValueDoesNotDependOnItsBatch) {
  // Bit for bit: the same point alone, first, last or in the padded tail.
  const Scenario s = PaperScenario();
  const World world = MakeWorld(s);
  const SlotScorer scorer(world);
  std::mt19937 rng(3);
  const RandomSlot r = MakeSlot(scorer, rng, 23);
  std::vector<double> all(23);
  JammingPowersBatch(scorer, r.state, r.x.data(), r.y.data(), 23, all.data());
  for (int i = 0; i < 23; ++i) {
    for (int len = 1; len <= 23 - i; len += 5) {
      std::vector<double> part(len);
      JammingPowersBatch(scorer, r.state, r.x.data() + i, r.y.data() + i, len, part.data());
      EXPECT_EQ(part[0], all[i]) << "point " << i << " in a batch of " << len;
    }
  }
}

TEST_P(EveBatchTest, SinglePrecisionSeedsTrackTheDoubleKernel) {
  // JammingBatchF32 seeds the worst-case grid: its gains and powers must be
  // those of the double kernel to float's accuracy. Coordinates within
  // ~200 m of the reference in float err by ~1.2e-5 m, so u by ~3e-7 and
  // each element's phase by pi (a + b) 3e-7 <= 1.3e-5 rad (8 x 8); float's
  // sin, cos, exp and log and the recurrence add ~1e-6. So |dg| stays below
  // 1e-4 sum_k |w_k| (the pattern's peak), and the power below 1e-4 of the
  // peak power; a wrong term (an axis, a sign, the path loss) errs by O(1).
  for (const int size : {2, 4, 8}) {
    Scenario s = PaperScenario();
    s.jammer.nx = s.jammer.ny = size;
    const SlotScorer scorer(MakeWorld(s));
    const Eigen::Vector2d ref = s.eve.nominal_position_m.head<2>();
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double worst_gain = 0.0, worst_power = 0.0;
    for (int t = 0; t < 100; ++t) {
      const int n = 1 + t % 41;
      const RandomSlot r = MakeSlot(scorer, rng, 1);
      std::vector<double> x(n), y(n), jam(n), re(n), im(n);
      std::vector<float> dx(n), dy(n), jam_f(n), re_f(n), im_f(n);
      for (int i = 0; i < n; ++i) {  // the double points, and their float offsets rounded
        x[i] = ref.x() + 60.0 * u(rng);
        y[i] = ref.y() + 60.0 * u(rng);
        dx[i] = static_cast<float>(x[i] - ref.x());
        dy[i] = static_cast<float>(y[i] - ref.y());
      }
      std::vector<float> w(2 * r.state.w_J.size());
      for (Eigen::Index k = 0; k < r.state.w_J.size(); ++k) {
        w[2 * k] = static_cast<float>(r.state.w_J[k].real());
        w[2 * k + 1] = static_cast<float>(r.state.w_J[k].imag());
      }
      JammingBatch(scorer, r.state, x.data(), y.data(), n, jam.data(), re.data(), im.data());
      JammingBatchF32(scorer, r.state, ref, dx.data(), dy.data(), n, w.data(), jam_f.data(), re_f.data(), im_f.data());
      const double l1 = r.state.w_J.cwiseAbs().sum();
      for (int i = 0; i < n; ++i) {
        // The pattern's peak power at this distance: P_J beta0 d^-alpha (sum |w_k|)^2.
        const double d2 = std::pow(x[i] - r.state.q_J_m.x(), 2) + std::pow(y[i] - r.state.q_J_m.y(), 2) +
                          std::pow(r.state.q_J_m.z(), 2);
        const double peak_w = s.jammer.power_w * s.beta0() * std::pow(d2, -0.5 * s.path_loss.jammer_eve) * l1 * l1;
        worst_gain = std::max(worst_gain, std::hypot(re_f[i] - re[i], im_f[i] - im[i]) / l1);
        worst_power = std::max(worst_power, std::abs(jam_f[i] - jam[i]) / peak_w);
      }
    }
    EXPECT_LT(worst_gain, 1e-4) << size;
    EXPECT_LT(worst_power, 1e-4) << size;
  }
  Scenario city = PaperScenario();
  city.environment.boxes = {{{105, 135}, {120, 160}, 25.0}};
  const SlotScorer map(MakeWorld(city));
  const SlotState slot = map.PrepareSlot({0, 0, 50}, Eigen::Vector3d::Zero(), Eigen::VectorXcd::Ones(16));
  float d = 0, w[32] = {}, out = 0, gr = 0, gi = 0;
  EXPECT_THROW(JammingBatchF32(map, slot, Eigen::Vector2d::Zero(), &d, &d, 1, w, &out, &gr, &gi), std::logic_error);
}

std::vector<std::int64_t> TargetsHere() {
  std::vector<std::int64_t> out;
  for (std::int64_t t : hwy::SupportedAndGeneratedTargets()) out.push_back(t);
  return out;
}

INSTANTIATE_TEST_SUITE_P(EveBatch, EveBatchTest, ::testing::ValuesIn(TargetsHere()),
                         [](const auto& p) { return std::string(hwy::TargetName(p.param)); });

}  // namespace
}  // namespace uavsec
