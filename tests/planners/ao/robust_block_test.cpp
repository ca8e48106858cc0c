#include "planners/ao/robust_block.hpp"

#include <cstdio>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "models/plan.hpp"
#include "models/see_bound.hpp"
#include "planners/ao/ao_planner.hpp"
#include "planners/ao/objective.hpp"
#include "planners/registry.hpp"
#include "tests/planners/test_plans.hpp"
#include "tests/models/expect_bug.hpp"

namespace uavsec {
namespace {

// The paper scenario in 10 slots of 4 s (the straight line needs 10 m/s of
// the 15 allowed): small enough for a test, same geometry.
Scenario TenSlots() {
  Scenario s = PaperScenario();
  s.mission.num_slots = 10;
  return s;
}

using uavsec::testing::EveBeamPlan;

TEST(RobustBlock, DerivativesOfTheRoundsNlpMatchCentralDifferences) {
  // Against central differences with h = 1e-7 (1 + |x|). The gradient and
  // Jacobian are analytic: measured <= 4e-7 relative, so 1e-5 cannot hide a
  // wrong sign, factor or index (an O(1) error). The Hessian is analytic in
  // the beam and forward differences of the gradient in q and phi: at the
  // round's start measured 2.6e-7 (beams) and 2.8e-6 (joint); away from it,
  // where kept points sit near jamming nulls whose features are ~1e-5 rad
  // wide, 3.7e-7 and 6.5e-4 (central differences in the block itself still
  // give 2.5e-4, and the check's own step changes it: the differences'
  // truncation, not a wrong term). The Hessian only steers IPOPT's steps.
  const Scenario s = TenSlots();
  const SlotScorer scorer(MakeWorld(s));
  const Plan plan = EveBeamPlan(s);
  RobustBlockOptions beams;
  beams.move_positions = beams.move_angles = false;
  const RobustDerivativeErrors b = RobustNlpDerivativeErrors(scorer, plan, beams);
  EXPECT_LT(b.first_order, 1e-5);
  EXPECT_LT(b.hessian_at_start, 1e-5);
  EXPECT_LT(b.hessian_away, 1e-5);
  const RobustDerivativeErrors j = RobustNlpDerivativeErrors(scorer, plan, RobustBlockOptions{});
  EXPECT_LT(j.first_order, 1e-5);
  EXPECT_LT(j.hessian_at_start, 1e-5);
  EXPECT_LT(j.hessian_away, 3e-3);
}

TEST(RobustBlock, RaisesTheWorstCaseSeeAndKeepsThePlanValid) {
  const Scenario s = TenSlots();
  const SlotScorer scorer(MakeWorld(s));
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
    EXPECT_TRUE(FindPlanViolations(MakeWorld(s), out).empty()) << FormatViolations(FindPlanViolations(MakeWorld(s), out));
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
  const SlotScorer scorer(MakeWorld(s));
  BoundObjective bound(scorer);
  test_support::ExpectBug([&] { OptimizeRobust(scorer, EveBeamPlan(s), {}, bound); });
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
  try {
    AoPlannerOptions::FromOptions({{"robust_rounds", "5"}}, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("robust_rounds=5 applies only with objective=worst"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(AoPlannerOptions::FromOptions({{"objective", "worst"}, {"robust_rounds", "5"}}, {}).robust.max_rounds, 5);
  try {
    MakeBuiltInPlanner("robust", {{"robust_rounds", "0"}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "planner 'robust': option robust_rounds=0: must be >= 1");
  }
  try {
    AoPlannerOptions::FromOptions({{"objective", "worst"}, {"robust_joint_rounds", "0"}}, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "option robust_joint_rounds=0: must be >= 1");
  }
  const auto robust = AoPlanner::MakeRobust({});
  EXPECT_EQ(robust->name(), "robust");
  EXPECT_EQ(dynamic_cast<const AoPlanner&>(*robust).options().objective, ObjectiveKind::kWorst);
}

TEST(AoPlannerTest, WorstObjectiveHistoryIsMonotoneAndBeatsTheBoundsPlan) {
  const Scenario s = TenSlots();
  const SlotScorer scorer(MakeWorld(s));
  AoPlannerOptions o;
  o.max_iterations = 2;
  o.robust.max_rounds = 3;
  o.joint_rounds = 2;
  AoPlanner bound("proposed", o);
  bound.Start(MakeWorld(s));
  o.objective = ObjectiveKind::kWorst;
  AoPlanner worst("robust", o);
  worst.Start(MakeWorld(s));
  WorstObjective objective(scorer);
  const double see_bound_plan = objective.Score(bound.plan()).see_bit_per_hz_per_j;
  const auto& its = worst.iterations();
  ASSERT_GE(its.size(), 2u);
  // Iteration 0 is the bound's optimum; the history's SEE stays the bound's,
  // and the worst case of the iterates never falls.
  EXPECT_EQ(objective.Score(its[0].plan).see_bit_per_hz_per_j, see_bound_plan);
  for (std::size_t k = 0; k < its.size(); ++k) {
    EXPECT_EQ(its[k].see_bound_bit_per_hz_per_j, ScorePlanByBound(scorer, its[k].plan).see_bit_per_hz_per_j);
    if (k > 0) {
      EXPECT_GE(objective.Score(its[k].plan).see_bit_per_hz_per_j, objective.Score(its[k - 1].plan).see_bit_per_hz_per_j);
    }
  }
  // Measured: 0.0224 -> 0.0340 with these few rounds.
  EXPECT_GT(objective.Score(worst.plan()).see_bit_per_hz_per_j, 1.2 * see_bound_plan);
  EXPECT_TRUE(FindPlanViolations(MakeWorld(s), worst.plan()).empty());
}

TEST(AoPlannerTest, WorstObjectiveFallsBackOnABaselineWithTheHigherWorstCase) {
  // Without worst-case iterations the loop returns its start, proposed's
  // optimum by the bound; on the paper scenario direct's optimum by the
  // bound has the higher worst case (0.022469 vs 0.021393, docs/results.md),
  // so the safety net must return the best baseline's plan, and say so in
  // an extra iteration.
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  WorstObjective objective(scorer);
  double best = 0.0;
  std::string best_name;
  for (const char* name : {"eve-oriented", "direct", "fixed-antenna"}) {
    const auto p = MakeBuiltInPlanner(name);
    p->Start(MakeWorld(s));
    const double see = objective.Score(dynamic_cast<const AoPlanner&>(*p).plan()).see_bit_per_hz_per_j;
    if (see > best) best = see, best_name = name;
  }
  const auto proposed = MakeBuiltInPlanner("proposed");
  proposed->Start(MakeWorld(s));
  const double see_proposed = objective.Score(dynamic_cast<const AoPlanner&>(*proposed).plan()).see_bit_per_hz_per_j;
  ASSERT_GT(best, see_proposed) << "the case needs a baseline that beats proposed by the worst case";

  const auto robust = MakeBuiltInPlanner("robust", {{"worst_iterations", "0"}});
  robust->Start(MakeWorld(s));
  const auto& r = dynamic_cast<const AoPlanner&>(*robust);
  EXPECT_EQ(objective.Score(r.plan()).see_bit_per_hz_per_j, best);
  ASSERT_EQ(r.iterations().size(), 2u);
  EXPECT_EQ(r.iterations().back().iteration, 1);
  EXPECT_EQ(r.iterations().back().beam_status, (BlockStatus{BlockOutcome::kReplaced, best_name}));
  EXPECT_EQ(r.iterations().back().beam_status.ToString(),
            "replaced by " + best_name + "'s optimum by the bound (higher worst case)");
  // The history's worst case never falls (its SEE by the bound may: the
  // loop accepts by the worst case).
  EXPECT_GT(objective.Score(r.iterations().back().plan).see_bit_per_hz_per_j,
            objective.Score(r.iterations().front().plan).see_bit_per_hz_per_j);
  EXPECT_TRUE(FindPlanViolations(MakeWorld(s), r.plan()).empty());

  // The baselines' configurations do not hold every plan of theirs (direct
  // may not leave the straight line): they get no safety net.
  const auto direct = MakeBuiltInPlanner("direct", {{"objective", "worst"}, {"worst_iterations", "0"}});
  direct->Start(MakeWorld(s));
  EXPECT_EQ(dynamic_cast<const AoPlanner&>(*direct).iterations().size(), 1u);
}

}  // namespace
}  // namespace uavsec

namespace uavsec {
namespace {

// Issue 12's acceptance: robust's worst-case SEE is at least every other
// planner's, on scenarios away from the paper's operating point (20 slots of
// 2 s, or 3 s for the 60 s flight, to keep the suite short; the geometry is
// the point). Measured with the default rounds (worst-case SEE, robust vs
// the best other): eve toward the line 0.0480 vs 0.0262 (direct), radius 20
// 0.0478 vs 0.0472 (proposed), radius 80 0.0307 vs 0.0151 (direct), user
// moved 0.0500 vs 0.0425 (direct), 60 s 0.0451 vs 0.0216 (direct).
struct Variant {
  const char* name;
  void (*edit)(Scenario&);
};

class RobustBeatsEveryPlanner : public ::testing::TestWithParam<Variant> {};

TEST_P(RobustBeatsEveryPlanner, ByTheWorstCase) {
  Scenario s = PaperScenario();
  s.mission.num_slots = 20;
  GetParam().edit(s);
  ASSERT_NO_THROW(s.Validate());
  const SlotScorer scorer(MakeWorld(s));
  WorstObjective objective(scorer);
  double best_other = 0.0;
  std::string best_name;
  for (const char* name : {"direct", "eve-oriented", "fixed-antenna", "proposed"}) {
    const auto p = MakeBuiltInPlanner(name);
    p->Start(MakeWorld(s));
    const double see = objective.Score(dynamic_cast<const AoPlanner&>(*p).plan()).see_bit_per_hz_per_j;
    if (see > best_other) best_other = see, best_name = name;
  }
  // Fewer rounds than the defaults, to keep the suite short: the claim is
  // about the method, and the defaults' numbers are in docs/results.md.
  const auto robust =
      MakeBuiltInPlanner("robust", {{"robust_rounds", "12"}, {"robust_joint_rounds", "3"}, {"worst_iterations", "1"}});
  robust->Start(MakeWorld(s));
  const Plan& plan = dynamic_cast<const AoPlanner&>(*robust).plan();
  EXPECT_TRUE(FindPlanViolations(MakeWorld(s), plan).empty());
  const double see = objective.Score(plan).see_bit_per_hz_per_j;
  std::printf("%s: robust %.6f, best other %.6f (%s)\n", GetParam().name, see, best_other, best_name.c_str());
  EXPECT_GE(see, best_other) << "best other: " << best_name;
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, RobustBeatsEveryPlanner,
    ::testing::Values(
        Variant{"eve_toward_flight_line", [](Scenario& s) { s.eve.nominal_position_m = {150.0, 60.0, 0.0}; }},
        Variant{"radius_20", [](Scenario& s) { s.eve.radius_m = 20.0; }},
        // 80 m around the paper's centre would hold the user (70.7 m away),
        // where no plan keeps any secrecy: the centre moves 28 m away from it.
        Variant{"radius_80", [](Scenario& s) {
                  s.eve.radius_m = 80.0;
                  s.eve.nominal_position_m = {170.0, 80.0, 0.0};
                }},
        Variant{"user_moved", [](Scenario& s) { s.user.position_m = {40.0, 170.0, 0.0}; }},
        Variant{"flight_60s", [](Scenario& s) { s.mission.flight_time_s = 60.0; }}),
    [](const ::testing::TestParamInfo<Variant>& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace uavsec
