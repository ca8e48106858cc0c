#include "models/see_bound.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "models/propulsion.hpp"
#include "planners/direct_path.hpp"
#include "tests/models/expect_bug.hpp"

namespace uavsec {
namespace {

TEST(SeeBoundTest, StraightLineWithoutJammingHasNoSecrecyAndHandEnergy) {
  // 400 m in 40 s: v = 10 m/s in every slot, dt = 1 s; no beam, so no
  // transmit energy, no rotation, and r_u = 9.8462 < r_e,bound = 9.9303
  // (docs/results.md), so every slot's secrecy is max(0, .) = 0.
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  const BoundScore b = ScorePlanByBound(scorer, DirectPathPlan(s));
  ASSERT_EQ(b.slots.size(), 40u);
  EXPECT_NEAR(b.propulsion_energy_j, 40.0 * PropulsionPower_w(s.propulsion, 10.0), 1e-9);
  EXPECT_EQ(b.ma_energy_j, 0.0);
  EXPECT_EQ(b.transmit_energy_j, 0.0);
  EXPECT_EQ(b.secrecy_bit_per_hz, 0.0);
  EXPECT_NEAR(b.slots[0].rate_user_bps_per_hz, 9.8462, 1e-4);
  EXPECT_NEAR(b.slots[0].rate_eve_bound_bps_per_hz, 9.9303, 1e-4);
}

TEST(SeeBoundTest, SumAgreesWithTheSlots) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  Plan plan = DirectPathPlan(s);
  for (int n = 1; n <= plan.num_slots(); ++n) plan.rows[n].w = Eigen::VectorXcd::Constant(16, {0.2, 0.1});
  BoundScore b = ScorePlanByBound(scorer, plan);
  double secrecy = 0.0, energy = 0.0;
  for (const SlotBoundTerms& t : b.slots) {
    secrecy += t.secrecy_rate_bps_per_hz * s.dt_s();
    energy += t.energy_j();
  }
  EXPECT_NEAR(b.secrecy_bit_per_hz, secrecy, 1e-12);
  EXPECT_NEAR(b.total_energy_j, energy, 1e-9);
  EXPECT_NEAR(b.see_bit_per_hz_per_j, secrecy / energy, 1e-15);
  // |w|^2 = 16 * 0.05 = 0.8: E_com = P_J 0.8 dt per slot.
  EXPECT_NEAR(b.transmit_energy_j, 40 * 10.0 * 0.8, 1e-9);
  plan.rows.pop_back();
  test_support::ExpectBug([&] { ScorePlanByBound(scorer, plan); });
}

TEST(SeeBoundTest, CeilingOfThePaperScenario) {
  const Scenario s = PaperScenario();
  const SeeCeiling c = ComputeSeeCeiling(SlotScorer(MakeWorld(s)));
  // The minimizer is stationary: P'(v*) = 0 by central differences, and
  // no speed on a grid over [0, V_max] is cheaper.
  const double v = c.min_power_speed_mps, h = 1e-4;
  EXPECT_NEAR((PropulsionPower_w(s.propulsion, v + h) - PropulsionPower_w(s.propulsion, v - h)) / (2 * h), 0.0, 1e-5);
  for (int i = 0; i <= 1500; ++i) EXPECT_GE(PropulsionPower_w(s.propulsion, i * 0.01), c.min_power_w - 1e-12);
  EXPECT_NEAR(c.rate_user_max_bps_per_hz, 9.8462, 1e-4);
  EXPECT_DOUBLE_EQ(c.see_bit_per_hz_per_j, c.rate_user_max_bps_per_hz / c.min_power_w);
  // Issue 4 quotes "about 0.0503 bit/Hz/J".
  EXPECT_NEAR(c.see_bit_per_hz_per_j, 0.0503, 5e-5);
}

}  // namespace
}  // namespace uavsec
