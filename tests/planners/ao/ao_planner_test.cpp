#include "planners/ao/ao_planner.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "models/keep_out.hpp"
#include "models/plan.hpp"
#include "models/rotation.hpp"
#include "models/see_bound.hpp"
#include "planners/direct_path.hpp"
#include "planners/registry.hpp"

namespace uavsec {
namespace {

TEST(AoPlannerTest, DefaultsValidateAndCommandLineOptionsParse) {
  EXPECT_NO_THROW(AoPlannerOptions{}.Validate());
  const AoPlannerOptions o = AoPlannerOptions::FromOptions(
      {{"max_iterations", "3"}, {"seed", "42"}, {"draws", "8"}, {"trust_region_m", "5.5"}}, {});
  EXPECT_EQ(o.max_iterations, 3);
  EXPECT_EQ(o.beam.seed, 42u);
  EXPECT_EQ(o.beam.randomization_draws, 8);
  EXPECT_EQ(o.trajectory.trust_region_m, 5.5);
  EXPECT_THROW(AoPlannerOptions::FromOptions({{"speed", "3"}}, {}), std::invalid_argument);
  EXPECT_THROW(AoPlannerOptions::FromOptions({{"max_iterations", "3x"}}, {}), std::invalid_argument);
  EXPECT_THROW(AoPlannerOptions::FromOptions({{"max_iterations", "-1"}}, {}), std::invalid_argument);
  EXPECT_EQ(AoPlannerOptions::FromOptions({{"trajectory_propulsion", "induced_sca"}}, {}).trajectory.propulsion,
            PropulsionSurrogate::kInducedSca);
  EXPECT_EQ(AoPlannerOptions::FromOptions({{"rank_one_tolerance", "1e-4"}}, {}).beam.rank_one_tolerance, 1e-4);
  EXPECT_THROW(AoPlannerOptions::FromOptions({{"init_angles", "up"}}, {}), std::invalid_argument);
  try {
    AoPlannerOptions::FromOptions({{"tolerance", "-1"}}, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "option tolerance=-1: must be >= 0");
  }
  // A nested section's rule is named by the option key the user typed, not
  // by the struct field behind it; every bad key is listed.
  try {
    AoPlannerOptions::FromOptions({{"trust_region_m", "-1"}, {"max_iterations", "-2"}, {"draws", "5"}}, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "option max_iterations=-2: must be >= 0\noption trust_region_m=-1: must be > 0");
  }
}

TEST(AoPlannerTest, SolverFailuresAreReportedAndTheHistoryStaysMonotone) {
  // IPOPT stopped after one iteration and CSDP after one: both blocks fail
  // in every AO iteration; each failure is in that iteration's status, the
  // SEE never drops and the plan stays valid.
  Scenario s = PaperScenario();
  s.mission.num_slots = 10;
  AoPlannerOptions o;
  o.max_iterations = 3;
  o.trajectory.ipopt_max_iterations = 1;
  AoPlanner traj_fails("proposed", o);
  traj_fails.Start(MakeWorld(s));
  ASSERT_GE(traj_fails.iterations().size(), 2u);
  for (std::size_t k = 1; k < traj_fails.iterations().size(); ++k) {
    const PlannerIteration& it = traj_fails.iterations()[k];
    EXPECT_EQ(it.trajectory_status.outcome, BlockOutcome::kFailed) << it.trajectory_status.ToString();
    EXPECT_EQ(it.trajectory_status.ToString().rfind("failed: Maximum_Iterations_Exceeded", 0), 0u)
        << it.trajectory_status.ToString();
    EXPECT_GE(it.see_bound_bit_per_hz_per_j, traj_fails.iterations()[k - 1].see_bound_bit_per_hz_per_j);
  }
  EXPECT_TRUE(FindPlanViolations(MakeWorld(s), traj_fails.plan()).empty());

  AoPlannerOptions b;
  b.max_iterations = 2;
  b.beam.solver = BeamBlockOptions::Solver::kCsdp;  // the failing solver
  b.beam.sdp.max_iterations = 1;
  AoPlanner beam_fails("proposed", b);
  beam_fails.Start(MakeWorld(s));
  const PlannerIteration& first = beam_fails.iterations().at(1);
  EXPECT_TRUE(first.beam_status.failed()) << first.beam_status.ToString();
  EXPECT_NE(first.beam_status.detail.find("slot"), std::string::npos) << first.beam_status.ToString();
  EXPECT_GT(first.beam_sdp_solves, 0);
  EXPECT_TRUE(FindPlanViolations(MakeWorld(s), beam_fails.plan()).empty());
  for (std::size_t k = 1; k < beam_fails.iterations().size(); ++k) {
    EXPECT_GE(beam_fails.iterations()[k].see_bound_bit_per_hz_per_j,
              beam_fails.iterations()[k - 1].see_bound_bit_per_hz_per_j);
  }
}

// The four planners on the paper scenario, planned once for every test below.
class PaperAo : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scenario_ = new Scenario(PaperScenario());
    world_ = new World(MakeWorld(*scenario_));
    for (const char* name : {"proposed", "eve-oriented", "direct", "fixed-antenna"}) {
      auto p = MakeBuiltInPlanner(name);
      p->Start(*world_);
      planners_.push_back(std::move(p));
    }
  }
  static void TearDownTestSuite() {
    planners_.clear();
    delete world_;
    delete scenario_;
  }
  static const AoPlanner& Get(const std::string& name) {
    for (const auto& p : planners_) {
      if (p->name() == name) return dynamic_cast<const AoPlanner&>(*p);
    }
    throw std::logic_error(name);
  }
  static double See(const std::string& name) {
    return ScorePlanByBound(SlotScorer(*world_), Get(name).plan()).see_bit_per_hz_per_j;
  }
  static Scenario* scenario_;
  static World* world_;
  static std::vector<std::unique_ptr<Planner>> planners_;
};
Scenario* PaperAo::scenario_ = nullptr;
World* PaperAo::world_ = nullptr;
std::vector<std::unique_ptr<Planner>> PaperAo::planners_;

TEST_F(PaperAo, EveryPlanIsValidAndEverySeeHistoryNeverDecreases) {
  for (const auto& p : planners_) {
    const AoPlanner& ao = dynamic_cast<const AoPlanner&>(*p);
    EXPECT_TRUE(FindPlanViolations(*world_, ao.plan()).empty()) << p->name();
    const auto& its = ao.iterations();
    ASSERT_GE(its.size(), 2u) << p->name();
    EXPECT_EQ(its.front().iteration, 0);
    for (std::size_t k = 1; k < its.size(); ++k) {
      EXPECT_GE(its[k].see_bound_bit_per_hz_per_j, its[k - 1].see_bound_bit_per_hz_per_j) << p->name() << " " << k;
      EXPECT_TRUE(FindPlanViolations(*world_, its[k].plan).empty()) << p->name() << " iteration " << k;
    }
    // The record is the plan's own score.
    EXPECT_DOUBLE_EQ(its.back().see_bound_bit_per_hz_per_j, See(p->name()));
  }
}

TEST_F(PaperAo, ProposedIsAtLeastEveryBaselineOnItsObjective) {
  const double proposed = See("proposed");
  for (const char* b : {"eve-oriented", "direct", "fixed-antenna"}) EXPECT_GE(proposed, See(b)) << b;
}

TEST_F(PaperAo, ProposedBeatsTheNaiveApproachAgainstTheCeiling) {
  // Issue 4: a general NLP over the whole plan, or slot by slot along the
  // straight line, reaches about 92% of r_u,max / min_v P_UAV(v).
  const double ceiling = ComputeSeeCeiling(SlotScorer(*world_)).see_bit_per_hz_per_j;
  EXPECT_GT(See("proposed") / ceiling, 0.92);
  EXPECT_LT(See("proposed"), ceiling);  // no valid plan can beat it
}

TEST_F(PaperAo, BaselinesKeepWhatTheyDoNotOptimize) {
  const Plan straight = DirectPathPlan(*scenario_);
  const Plan& direct = Get("direct").plan();
  for (int n = 0; n <= direct.num_slots(); ++n) EXPECT_EQ(direct.rows[n].q_m, straight.rows[n].q_m);
  const Plan& fixed = Get("fixed-antenna").plan();
  for (const PlanRow& r : fixed.rows) EXPECT_EQ(r.phi_rad, scenario_->initial_angles_rad);
  EXPECT_EQ(ScorePlanByBound(SlotScorer(*world_), fixed).ma_energy_j, 0.0);
  Plan pointed = Get("eve-oriented").plan();
  PointAtEve(*scenario_, pointed);
  for (int n = 1; n <= pointed.num_slots(); ++n) {
    EXPECT_EQ(pointed.rows[n].phi_rad, Get("eve-oriented").plan().rows[n].phi_rad) << n;
  }
}

TEST_F(PaperAo, SameSeedSameBeamsAndAGivenInitialPlanIsItsStart) {
  // Rerun `direct` (the cheapest) with the default seed: identical plan.
  auto again = MakeBuiltInPlanner("direct");
  again->Start(*world_);
  const Plan& a = dynamic_cast<const AoPlanner&>(*again).plan();
  const Plan& b = Get("direct").plan();
  for (int n = 0; n <= a.num_slots(); ++n) EXPECT_EQ(a.rows[n].w, b.rows[n].w) << n;

  AoPlannerOptions one;
  one.max_iterations = 1;
  AoPlanner from(std::string("proposed"), one);
  from.SetInitialPlan(Get("proposed").plan());
  from.Start(*world_);
  EXPECT_DOUBLE_EQ(from.iterations().front().see_bound_bit_per_hz_per_j, See("proposed"));
  EXPECT_GE(from.iterations().back().see_bound_bit_per_hz_per_j, See("proposed"));

  Plan bad = DirectPathPlan(*scenario_);
  bad.rows[5].q_m.x() += 100.0;  // a jump beyond V_max dt
  AoPlanner broken(std::string("proposed"), one);
  broken.SetInitialPlan(bad);
  EXPECT_THROW(broken.Start(*world_), PlannerError);
}

}  // namespace
}  // namespace uavsec

namespace uavsec {
namespace {

TEST(AoPlannerCityTest, TheProposedPathKeepsOutOfABuildingInTheWayOfItsOpenGroundOptimum) {
  // Over open ground the proposed path bows north toward the eve (y up to
  // ~65 m around x = 100 - 170). A 70 m tower over [110, 140] x [30, 80]
  // stands in that bow; the straight line (y = 0) is clear of it.
  Scenario city = PaperScenario();
  city.environment.boxes.push_back({{110.0, 30.0}, {140.0, 80.0}, 70.0});
  const World city_world = MakeWorld(city);
  const std::vector<KeepOut> keep = city_world.keep_outs();
  ASSERT_EQ(keep.size(), 1u);
  const auto enters = [&](const Plan& p) {
    for (int n = 1; n <= p.num_slots(); ++n) {
      if (keep[0].Intersects(p.rows[n - 1].q_m.head<2>(), p.rows[n].q_m.head<2>())) return true;
    }
    return false;
  };
  auto open = MakeBuiltInPlanner("proposed");
  open->Start(MakeWorld(PaperScenario()));
  ASSERT_TRUE(enters(dynamic_cast<const AoPlanner&>(*open).plan())) << "the test needs the tower in the way";

  auto planner = MakeBuiltInPlanner("proposed");
  planner->Start(city_world);
  const AoPlanner& ao = dynamic_cast<const AoPlanner&>(*planner);
  EXPECT_TRUE(FindPlanViolations(city_world, ao.plan()).empty()) << FormatViolations(FindPlanViolations(city_world, ao.plan()));
  EXPECT_FALSE(enters(ao.plan()));
  for (const PlannerIteration& it : ao.iterations()) EXPECT_TRUE(FindPlanViolations(city_world, it.plan).empty());
  // Still better than the straight line's direct baseline.
  auto direct = MakeBuiltInPlanner("direct");
  direct->Start(city_world);
  EXPECT_GT(ao.iterations().back().see_bound_bit_per_hz_per_j,
            dynamic_cast<const AoPlanner&>(*direct).iterations().back().see_bound_bit_per_hz_per_j);
}

TEST(AoPlannerCityTest, NoCollisionFreePathIsSaidClearly) {
  // A wall across the whole corridor, taller than the flight level.
  Scenario city = PaperScenario();
  city.environment.boxes.push_back({{40.0, -400.0}, {50.0, 400.0}, 70.0});
  auto planner = MakeBuiltInPlanner("proposed");
  try {
    planner->Start(MakeWorld(city));
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("longer than V_max T"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uavsec

namespace uavsec {
namespace {

// A nested block's rule is named by its path under the planner's options,
// once (it used to be repeated inside "AoPlannerOptions::trajectory = .").
TEST(AoPlannerTest, NestedOptionsAreNamedByTheirPathOnce) {
  AoPlannerOptions o;
  o.trajectory.trust_region_m = -1;
  o.beam.sdp.max_iterations = 0;
  try {
    o.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "Invalid configuration. AoPlannerOptions::trajectory.trust_region_m = -1. Violated constraint: must be > 0\n"
                 "Invalid configuration. AoPlannerOptions::beam.sdp.max_iterations = 0. Violated constraint: must be >= 1");
  }
}

}  // namespace
}  // namespace uavsec
