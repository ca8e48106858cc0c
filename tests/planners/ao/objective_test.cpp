#include "planners/ao/objective.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "models/see_bound.hpp"
#include "models/worst_case.hpp"
#include "planners/ao/angle_block.hpp"
#include "planners/ao/beam_block.hpp"
#include "planners/ao/trajectory_block.hpp"
#include "tests/planners/test_plans.hpp"

namespace uavsec {
namespace {

using uavsec::testing::EveBeamPlan;

TEST(ObjectiveTest, BoundIsThePapersBoundToTheLastDigit) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  const Plan plan = EveBeamPlan(s);
  BoundObjective bound(scorer);
  const BoundScore a = bound.Score(plan), b = ScorePlanByBound(scorer, plan);
  EXPECT_EQ(a.see_bit_per_hz_per_j, b.see_bit_per_hz_per_j);
  for (std::size_t n = 0; n < a.slots.size(); ++n) EXPECT_EQ(a.slots[n].rate_eve_bound_bps_per_hz, b.slots[n].rate_eve_bound_bps_per_hz);
  EXPECT_TRUE(bound.last_eve_positions_m().empty());
}

TEST(ObjectiveTest, WorstTakesEachSlotsEveRateFromTheSearch) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  const Plan plan = EveBeamPlan(s);
  WorstObjective worst(scorer);
  const BoundScore w = worst.Score(plan);
  const BoundScore b = ScorePlanByBound(scorer, plan);
  WorstCaseSearch search(scorer);
  double secrecy = 0.0;
  for (int n = 1; n <= plan.num_slots(); ++n) {
    const PlanRow& r = plan.rows[n];
    const WorstCaseResult found = search.Find(scorer.PrepareSlot(r.q_m, r.phi_rad, r.w));
    const SlotBoundTerms& t = w.slots[n - 1];
    EXPECT_EQ(t.rate_eve_bound_bps_per_hz, found.rate_bps_per_hz) << "slot " << n;
    EXPECT_EQ(worst.last_eve_positions_m()[n - 1], found.position_m);
    EXPECT_EQ(t.rate_user_bps_per_hz, b.slots[n - 1].rate_user_bps_per_hz);
    EXPECT_EQ(t.secrecy_rate_bps_per_hz, std::max(0.0, t.rate_user_bps_per_hz - found.rate_bps_per_hz));
    // Every peak it reports lies in the disk and is no higher than the worst
    // (the search scored each of them on its way).
    const SlotState st = scorer.PrepareSlot(r.q_m, r.phi_rad, r.w);
    for (const Eigen::Vector2d& p : worst.last_hot_spots_m()[n - 1]) {
      EXPECT_LE((p - s.eve.nominal_position_m.head<2>()).norm(), s.eve.radius_m * (1 + 1e-12));
      EXPECT_LE(scorer.EveRate_bps_per_hz(st, p.x(), p.y()), found.rate_bps_per_hz * (1 + 1e-12)) << "slot " << n;
    }
    secrecy += t.secrecy_rate_bps_per_hz * s.dt_s();
  }
  EXPECT_EQ(w.total_energy_j, b.total_energy_j);
  EXPECT_NEAR(w.see_bit_per_hz_per_j, secrecy / b.total_energy_j, 1e-15);
  // The worst case is never better than the bound says... it is worse here:
  // the eve-pointing beam leaves nulls in the disk (docs/results.md).
  EXPECT_LT(w.see_bit_per_hz_per_j, b.see_bit_per_hz_per_j);
}

TEST(ObjectiveTest, ScoreSlotIsTheSlotOfScore) {
  // The angle block rescores single slots: they must be the whole plan's.
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  const Plan plan = EveBeamPlan(s);
  BoundObjective bound(scorer);
  WorstObjective worst(scorer);
  for (PlanObjective* o : {static_cast<PlanObjective*>(&bound), static_cast<PlanObjective*>(&worst)}) {
    const BoundScore all = o->Score(plan);
    for (int n = 1; n <= plan.num_slots(); ++n) {
      const SlotBoundTerms t = o->ScoreSlot(plan.rows[n - 1], plan.rows[n]);
      EXPECT_EQ(t.rate_eve_bound_bps_per_hz, all.slots[n - 1].rate_eve_bound_bps_per_hz) << ToString(o->kind()) << n;
      EXPECT_EQ(t.secrecy_rate_bps_per_hz, all.slots[n - 1].secrecy_rate_bps_per_hz) << ToString(o->kind()) << n;
      EXPECT_EQ(t.energy_j(), all.slots[n - 1].energy_j()) << ToString(o->kind()) << n;
    }
  }
}

// The bound's three blocks take the objective that judges their steps: with
// the worst case each keeps its promise (never below the input) by the
// worst case, and the default overload is the bound's to the last digit.
TEST(ObjectiveTest, TheBoundsBlocksAcceptByTheObjectiveTheyAreGiven) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  const Plan plan = EveBeamPlan(s);
  WorstObjective worst(scorer);
  const double start = worst.Score(plan).see_bit_per_hz_per_j;

  AngleBlockOptions angle;
  angle.max_iterations = 5;
  const Plan a = OptimizeAngles(scorer, plan, angle, worst);
  // From the eve-pointing straight line (worst case 0.0010) the angles reach
  // 0.0032 and the beams 0.0206: each block really moves the worst case.
  EXPECT_GT(worst.Score(a).see_bit_per_hz_per_j, start);
  BoundObjective bound(scorer);
  const Plan by_bound = OptimizeAngles(scorer, plan, angle, bound), by_default = OptimizeAngles(scorer, plan, angle);
  for (int n = 1; n <= plan.num_slots(); ++n) {
    EXPECT_EQ(by_bound.rows[n].phi_rad, by_default.rows[n].phi_rad) << n;
    EXPECT_EQ(by_bound.rows[n].w, by_default.rows[n].w) << n;
  }

  BeamBlockOptions beam;
  beam.max_dinkelbach_iterations = 2;
  const Plan b = OptimizeBeams(scorer, plan, beam, worst);
  EXPECT_GT(worst.Score(b).see_bit_per_hz_per_j, start);

  TrajectoryBlockOptions trajectory;
  trajectory.max_sca_iterations = 3;
  // The trajectory's bound surrogate finds no step the worst case accepts
  // here (measured: none); the promise is what is checked.
  const Plan t = OptimizeTrajectory(scorer, b, trajectory, worst);
  EXPECT_GE(worst.Score(t).see_bit_per_hz_per_j, worst.Score(b).see_bit_per_hz_per_j);
}

TEST(ObjectiveTest, KindsParseAndABadOneNamesTheValidOnes) {
  EXPECT_EQ(ParseObjectiveKind("bound"), ObjectiveKind::kBound);
  EXPECT_EQ(ParseObjectiveKind("worst"), ObjectiveKind::kWorst);
  EXPECT_EQ(ToString(ObjectiveKind::kWorst), "worst");
  try {
    ParseObjectiveKind("mean");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("valid: bound, worst"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uavsec
