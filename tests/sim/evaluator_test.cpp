#include "sim/evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "planners/direct_path.hpp"
#include "sim/engine.hpp"

namespace uavsec {
namespace {

TEST(EvaluatorTest, DirectPlanTotalsByHand) {
  const Scenario s = PaperScenario();
  const Evaluator evaluator(MakeWorld(s));
  const Evaluation ev = evaluator.Evaluate(DirectPathPlan(s));
  ASSERT_TRUE(ev.valid);
  ASSERT_EQ(ev.slots.size(), 40u);
  // 10 m/s for 40 one-second slots: E_prop = 40 * P(10) = 40 * 195.78809162 J.
  EXPECT_NEAR(ev.totals.propulsion_energy_j, 40 * 195.78809162354878, 1e-9);
  EXPECT_EQ(ev.totals.ma_energy_j, 0.0);
  EXPECT_EQ(ev.totals.transmit_energy_j, 0.0);
  // No jamming: the bound's eve rate is the same in every slot, and so is the
  // user rate; SEE = sum (r_u - r_e) dt / E.
  const double r_e = ev.slots[0].rate_eve_bound_bps_per_hz;
  for (const SlotMetrics& m : ev.slots) {
    EXPECT_DOUBLE_EQ(m.rate_eve_bound_bps_per_hz, r_e);
    EXPECT_DOUBLE_EQ(m.speed_mps, 10.0);
    // The nominal point is in the disk: the worst case is at least its rate.
    EXPECT_GE(m.rate_eve_worst_bps_per_hz,
              evaluator.scorer().EveRate_bps_per_hz(
                  evaluator.scorer().PrepareSlot(DirectPathPlan(s).rows[m.n].q_m, Eigen::Vector3d::Zero(),
                                                 Eigen::VectorXcd::Zero(16)),
                  150, 100) - 1e-12);
  }
  // Without jamming the nominal eve (180.3 m from the BS) hears the BS better
  // than the user (180.7 m) by the bound: no secrecy at all (docs/results.md).
  EXPECT_GT(r_e, ev.slots[0].rate_user_bps_per_hz);
  EXPECT_EQ(ev.totals.secrecy_bound_bit_per_hz, 0.0);
  EXPECT_EQ(ev.totals.see_bound_bit_per_hz_per_j, 0.0);
  EXPECT_NEAR(ev.totals.see_bound_bit_per_hz_per_j, ev.totals.secrecy_bound_bit_per_hz / ev.totals.total_energy_j,
              1e-15);
}

TEST(EvaluatorTest, InvalidPlanIsReportedNotScored) {
  const Scenario s = PaperScenario();
  Plan p = DirectPathPlan(s);
  p.rows[3].q_m.y() = 30;
  const Evaluation ev = Evaluator(MakeWorld(s)).Evaluate(p);
  EXPECT_FALSE(ev.valid);
  EXPECT_TRUE(ev.slots.empty());
  EXPECT_EQ(ev.violations.size(), 2u);  // slots 3 and 4 exceed V_max dt
}

TEST(EvaluatorTest, BoundOnlyModeLeavesTheWorstCaseUndefined) {
  const Scenario s = PaperScenario();
  EvaluatorOptions o;
  o.worst_case = false;
  const Evaluation ev = Evaluator(MakeWorld(s), o).Evaluate(DirectPathPlan(s));
  EXPECT_TRUE(std::isnan(ev.slots[0].rate_eve_worst_bps_per_hz));
  EXPECT_TRUE(std::isnan(ev.totals.see_worst_bit_per_hz_per_j));
  EXPECT_FALSE(std::isnan(ev.totals.see_bound_bit_per_hz_per_j));
}

TEST(EvaluatorTest, CertifiedSeeIsALowerBoundOfTheWorstCase) {
  // Without jamming the eve rate is the unjammed log2(1 + S / sigma^2) in
  // every slot: the certificate must be within the gap of the search's
  // maximum, and the certified SEE recomputes from its slots.
  const Scenario s = PaperScenario();
  EvaluatorOptions o;
  o.certify = true;
  const Evaluator evaluator(MakeWorld(s), o);
  const Evaluation ev = evaluator.Evaluate(DirectPathPlan(s));
  ASSERT_TRUE(ev.valid);
  double secrecy = 0.0;
  for (const SlotMetrics& m : ev.slots) {
    EXPECT_TRUE(m.certified);
    EXPECT_GE(m.rate_eve_certified_bps_per_hz, m.rate_eve_worst_bps_per_hz);
    EXPECT_LE(m.rate_eve_certified_bps_per_hz - m.rate_eve_worst_bps_per_hz, o.certificate.gap_bps_per_hz);
    secrecy += std::max(0.0, m.rate_user_bps_per_hz - m.rate_eve_certified_bps_per_hz) * s.dt_s();
  }
  EXPECT_DOUBLE_EQ(ev.totals.secrecy_certified_bit_per_hz, secrecy);
  EXPECT_EQ(ev.totals.uncertified_slots, 0);
  EXPECT_LE(ev.totals.see_certified_bit_per_hz_per_j, ev.totals.see_worst_bit_per_hz_per_j);
  // Without certify: NaN, and certify needs the search.
  EXPECT_TRUE(std::isnan(Evaluator(MakeWorld(s)).Evaluate(DirectPathPlan(s)).totals.see_certified_bit_per_hz_per_j));
  o.worst_case = false;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(EvaluatorTest, RotationAndJammingEnergiesAddUp) {
  const Scenario s = PaperScenario();
  Plan p = DirectPathPlan(s);
  for (int n = 1; n <= 40; ++n) {
    p.rows[n].phi_rad.x() = n % 2 ? 0.5 : 0.0;  // 0.5 rad every slot
    p.rows[n].w.setZero();
    p.rows[n].w[0] = 0.5;  // |w|^2 = 0.25 -> 2.5 J per slot
  }
  const Evaluation ev = Evaluator(MakeWorld(s)).Evaluate(p);
  ASSERT_TRUE(ev.valid);
  EXPECT_NEAR(ev.totals.transmit_energy_j, 40 * 2.5, 1e-12);
  // Each slot: t = 0.5 / pi, P = 2 + 0.05 * 0.5.
  EXPECT_NEAR(ev.totals.ma_energy_j, 40 * 2.025 * 0.5 / std::numbers::pi, 1e-12);
  EXPECT_NEAR(ev.totals.total_energy_j,
              ev.totals.propulsion_energy_j + ev.totals.ma_energy_j + ev.totals.transmit_energy_j, 1e-9);
}

}  // namespace
}  // namespace uavsec

namespace uavsec {
namespace {

// A flown path of the wrong length is the engine's bug, not the user's
// input: std::logic_error (exit 1), never std::invalid_argument (exit 2).
TEST(EvaluatorTest, FlownShapeMismatchIsABugNotBadInput) {
  const Scenario s = PaperScenario();
  const Evaluator evaluator(MakeWorld(s));
  const Plan flown = DirectPathPlan(s);
  try {
    evaluator.EvaluateFlown(flown, std::vector<double>(3, 1.0));
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    FAIL() << "read as bad input (exit 2): " << e.what();
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("EvaluateFlown"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uavsec

namespace uavsec {
namespace {

TEST(EvaluatorTest, OptionsNameNestedFieldsAndTheCertifyRule) {
  EvaluatorOptions o;
  o.worst_case = false;
  o.certify = true;
  o.tolerances.position_m = -1;
  try {
    o.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "Invalid configuration. EvaluatorOptions::tolerances.position_m = -1. Violated constraint: must be >= 0\n"
                 "Invalid configuration. EvaluatorOptions::certify = true. Violated constraint: needs worst_case (the "
                 "certificate starts from the search)");
  }
  EngineOptions engine;
  engine.deviation_samples_per_slot = 0;
  engine.evaluator.worst_case_options.tolerance_m = 0;
  try {
    engine.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "Invalid configuration. EngineOptions::deviation_samples_per_slot = 0. Violated constraint: must be >= 1\n"
                 "Invalid configuration. EngineOptions::evaluator.worst_case_options.tolerance_m = 0. Violated "
                 "constraint: must be > 0");
  }
}

}  // namespace
}  // namespace uavsec
