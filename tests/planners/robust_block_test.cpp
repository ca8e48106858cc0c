#include "planners/robust_block.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "models/plan.hpp"
#include "planners/ao_planner.hpp"
#include "planners/direct_path.hpp"
#include "planners/objective.hpp"
#include "planners/straight_planner.hpp"

namespace uavsec {
namespace {

// The paper scenario in 10 slots of 4 s (the straight line needs 10 m/s of
// the 15 allowed): small enough for a test, same geometry.
Scenario TenSlots() {
  Scenario s = PaperScenario();
  s.mission.num_slots = 10;
  return s;
}

// The straight line with the MRT beam toward the nominal eve in every slot.
Plan EveBeamPlan(const Scenario& s) {
  Plan plan = DirectPathPlan(s);
  for (int n = 1; n <= plan.num_slots(); ++n) plan.rows[n].w = EveMrtBeam(s, plan.rows[n].q_m, plan.rows[n].phi_rad);
  return plan;
}

TEST(RobustBlock, DerivativesOfTheRoundsNlpMatchCentralDifferences) {
  // Gradient, Jacobian and the Hessian of the Lagrangian (analytic in the
  // beam, differences of the analytic gradient in q and phi) against central
  // differences with h = 1e-7 (1 + |x|). Measured: 2.6e-7 (beams) and 2.8e-6
  // (joint: its q and phi columns are forward differences) relative; a wrong
  // sign, factor or index is an O(1) error, so 1e-5 cannot hide one.
  const Scenario s = TenSlots();
  const SlotScorer scorer(s);
  const Plan plan = EveBeamPlan(s);
  RobustBlockOptions beams;
  beams.move_positions = beams.move_angles = false;
  EXPECT_LT(RobustNlpDerivativeError(scorer, plan, beams), 1e-5);
  RobustBlockOptions joint;
  EXPECT_LT(RobustNlpDerivativeError(scorer, plan, joint), 1e-5);
}

TEST(RobustBlock, RaisesTheWorstCaseSeeAndKeepsThePlanValid) {
  const Scenario s = TenSlots();
  const SlotScorer scorer(s);
  const Plan start = EveBeamPlan(s);
  WorstObjective objective(scorer);
  const double see0 = objective.Score(start).see_bit_per_hz_per_j;
  RobustCuts cuts;
  for (const bool joint : {false, true}) {
    RobustBlockOptions o;
    o.max_rounds = 4;
    o.move_positions = o.move_angles = joint;
    RobustBlockReport rep;
    const Plan out = OptimizeRobust(scorer, start, o, objective, &rep, &cuts);
    EXPECT_TRUE(FindPlanViolations(s, out).empty()) << FormatViolations(FindPlanViolations(s, out));
    const double see = objective.Score(out).see_bit_per_hz_per_j;
    EXPECT_EQ(rep.see_initial_bit_per_hz_per_j, see0);
    EXPECT_EQ(rep.see_final_bit_per_hz_per_j, see);
    // The MRT beam jams the user as hard as the eve and leaves nulls in the
    // disk (worst-case SEE 0.0010): four rounds must find far better
    // (measured: 0.0217 beams only, 0.0185 joint from the same start).
    EXPECT_GT(see, see0 * 5) << "joint " << joint;
    EXPECT_GE(rep.rounds, 1);
    EXPECT_LE(rep.rounds, 4);
    EXPECT_LE(rep.accepted, rep.rounds);
    // The points learned stay for the next call.
    EXPECT_EQ(static_cast<int>(cuts.points.size()), s.mission.num_slots);
    int kept = 0;
    for (const auto& p : cuts.points) kept += static_cast<int>(p.size());
    EXPECT_EQ(kept, rep.kept_points);
  }
}

TEST(RobustBlock, RefusesTheBoundObjectiveAndBadOptions) {
  const Scenario s = TenSlots();
  const SlotScorer scorer(s);
  BoundObjective bound(scorer);
  EXPECT_THROW(OptimizeRobust(scorer, EveBeamPlan(s), {}, bound), std::invalid_argument);
  RobustBlockOptions o;
  o.max_rounds = 0;
  try {
    o.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_rounds"), std::string::npos) << e.what();
  }
}

TEST(AoPlannerTest, ObjectiveOptionSelectsTheWorstCaseAndNamesTheValidValues) {
  EXPECT_EQ(AoPlannerOptions::FromOptions({}, {}).objective, ObjectiveKind::kBound);
  EXPECT_EQ(AoPlannerOptions::FromOptions({{"objective", "worst"}}, {}).objective, ObjectiveKind::kWorst);
  try {
    AoPlannerOptions::FromOptions({{"objective", "average"}}, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("valid: bound, worst"), std::string::npos) << e.what();
  }
  const auto robust = AoPlanner::MakeRobust({});
  EXPECT_EQ(robust->name(), "robust");
  EXPECT_EQ(dynamic_cast<const AoPlanner&>(*robust).options().objective, ObjectiveKind::kWorst);
}

TEST(AoPlannerTest, WorstObjectiveHistoryIsMonotoneAndBeatsTheBoundsPlan) {
  const Scenario s = TenSlots();
  const SlotScorer scorer(s);
  AoPlannerOptions o;
  o.max_iterations = 2;
  o.robust.max_rounds = 3;
  o.joint_rounds = 2;
  AoPlanner bound("proposed", o);
  bound.Start(s);
  o.objective = ObjectiveKind::kWorst;
  AoPlanner worst("robust", o);
  worst.Start(s);
  WorstObjective objective(scorer);
  const double see_bound_plan = objective.Score(bound.plan()).see_bit_per_hz_per_j;
  const auto& its = worst.iterations();
  ASSERT_GE(its.size(), 2u);
  // Iteration 0 is the bound's optimum, scored by the worst case.
  EXPECT_EQ(its[0].see_bound_bit_per_hz_per_j, see_bound_plan);
  for (std::size_t k = 1; k < its.size(); ++k) {
    EXPECT_GE(its[k].see_bound_bit_per_hz_per_j, its[k - 1].see_bound_bit_per_hz_per_j);
    EXPECT_EQ(objective.Score(its[k].plan).see_bit_per_hz_per_j, its[k].see_bound_bit_per_hz_per_j);
  }
  // Measured: 0.0224 -> 0.0340 with these few rounds.
  EXPECT_GT(objective.Score(worst.plan()).see_bit_per_hz_per_j, 1.2 * see_bound_plan);
  EXPECT_TRUE(FindPlanViolations(s, worst.plan()).empty());
}

}  // namespace
}  // namespace uavsec
