#include "planners/ao/angle_block.hpp"

#include <cmath>
#include <algorithm>
#include <numbers>

#include <gtest/gtest.h>

#include "models/rotation.hpp"
#include "models/see_bound.hpp"
#include "planners/direct_path.hpp"
#include "planners/straight_planner.hpp"
#include "tests/models/expect_bug.hpp"

namespace uavsec {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;

TEST(AngleBlockTest, DefaultsValidateAndBadFieldsAreNamed) {
  EXPECT_NO_THROW(AngleBlockOptions{}.Validate());
  AngleBlockOptions o;
  o.backtrack_factor = 1.5;
  o.armijo_kappa = -1.0;
  try {
    o.Validate();
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("backtrack_factor = 1.5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("armijo_kappa = -1"), std::string::npos) << msg;
  }
}

TEST(AngleBlockTest, ProjectionIsEuclideanNotAForwardClamp) {
  // min |x - (0, 0.3, 0)|^2 s.t. |x1 - 0| <= 0.1, |x2 - x1| <= 0.1, |x3 - x2| <= 0.1.
  // By symmetry x1 = x3 = s, x2 = s + 0.1 with both steps active:
  // min 2 s^2 + (s - 0.2)^2 -> s = 1/15 (KKT multipliers 2/15 >= 0). A forward
  // clamp would give (0, 0.1, 0) instead, which is farther from the input.
  const std::vector<double> p = ProjectAngleSequence({0.0, 0.3, 0.0}, 0.0, kHalfPi, 0.1);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[0], 1.0 / 15.0, 1e-9);
  EXPECT_NEAR(p[1], 1.0 / 15.0 + 0.1, 1e-9);
  EXPECT_NEAR(p[2], 1.0 / 15.0, 1e-9);
}

TEST(AngleBlockTest, ProjectionHoldsTheBoxAndTheFixedStart) {
  // (0.3, 0.3) from start 0 with step 0.1: x1 = 0.1, x2 = 0.2 (KKT: mu = 0.6, 0.2).
  std::vector<double> p = ProjectAngleSequence({0.3, 0.3}, 0.0, kHalfPi, 0.1);
  EXPECT_NEAR(p[0], 0.1, 1e-12);
  EXPECT_NEAR(p[1], 0.2, 1e-9);
  // The box wins over a large step limit.
  p = ProjectAngleSequence({2.0, -3.0}, 1.5, kHalfPi, 10.0);
  EXPECT_DOUBLE_EQ(p[0], kHalfPi);
  EXPECT_DOUBLE_EQ(p[1], -kHalfPi);
  // A feasible sequence is its own projection.
  p = ProjectAngleSequence({0.05, 0.1, 0.02}, 0.0, kHalfPi, 0.1);
  EXPECT_NEAR(p[0], 0.05, 1e-14);
  EXPECT_NEAR(p[1], 0.1, 1e-14);
  EXPECT_NEAR(p[2], 0.02, 1e-14);
  test_support::ExpectBug([] { ProjectAngleSequence({0.0}, 2.0, kHalfPi, 0.1); });
}

TEST(AngleBlockTest, PointAtEveAimsTheBoresightWhereTheRateLimitAllows) {
  const Scenario s = PaperScenario();
  Plan plan = DirectPathPlan(s);
  PointAtEve(s, plan);
  EXPECT_TRUE(FindPlanViolations(MakeWorld(s), plan).empty());
  int aimed = 0;
  for (int n = 1; n <= plan.num_slots(); ++n) {
    const Eigen::Vector3d boresight = ArrayOrientation(plan.rows[n].phi_rad).col(2);
    const Eigen::Vector3d to_eve = (s.eve.nominal_position_m - plan.rows[n].q_m).normalized();
    if (boresight.dot(to_eve) > 1.0 - 1e-12) ++aimed;
  }
  // Where the pointing would turn faster than omega (leaving nadir in slot
  // 1, the azimuth swing while passing the eve) the projection lags behind;
  // every other slot must aim exactly.
  EXPECT_GE(aimed, plan.num_slots() - 3);
}

// Paper scenario, straight line, a fixed beam (MRT at the eve from nadir at
// half power): the angles now matter for both rates.
Plan BeamedPlan(const Scenario& s) {
  Plan plan = DirectPathPlan(s);
  for (int n = 1; n <= plan.num_slots(); ++n) {
    plan.rows[n].w = 0.5 * EveMrtBeam(s, plan.rows[n].q_m, Eigen::Vector3d::Zero());
  }
  return plan;
}

TEST(AngleBlockTest, RaisesTheSeeAndTouchesOnlyTheAngles) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  const Plan start = BeamedPlan(s);
  const double see0 = ScorePlanByBound(scorer, start).see_bit_per_hz_per_j;
  AngleBlockReport report;
  const Plan out = OptimizeAngles(scorer, start, {}, &report);
  const double see1 = ScorePlanByBound(scorer, out).see_bit_per_hz_per_j;
  EXPECT_GT(see1, see0 * 1.01) << report.status;
  EXPECT_TRUE(FindPlanViolations(MakeWorld(s), out).empty());
  for (int n = 0; n <= out.num_slots(); ++n) {
    EXPECT_EQ(out.rows[n].q_m, start.rows[n].q_m);
    EXPECT_EQ(out.rows[n].w, start.rows[n].w);
  }
  EXPECT_GT(report.iterations, 0);
}

TEST(AngleBlockTest, SeeNeverDecreasesStepByStep) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  Plan plan = BeamedPlan(s);
  AngleBlockOptions one;
  one.max_iterations = 1;
  double see = ScorePlanByBound(scorer, plan).see_bit_per_hz_per_j;
  for (int k = 0; k < 8; ++k) {
    plan = OptimizeAngles(scorer, plan, one);
    const double next = ScorePlanByBound(scorer, plan).see_bit_per_hz_per_j;
    EXPECT_GE(next, see);
    see = next;
  }
}

TEST(AngleBlockTest, ClimbsNearlyAllTheWayToTheGridOptimumOfOneSlot) {
  // One slot, so the objective is a function of (phi_x, phi_z) alone and an
  // exhaustive grid is an independent answer. The landscape has a narrow
  // curved ridge along the user's near-null (gradient ~2e-4 along it, ~1
  // across), which a first-order method climbs slowly: the property asserted
  // is that the block realizes >= 99% of the gain the grid's best point offers.
  Scenario s = PaperScenario();
  s.mission.num_slots = 1;
  s.mission.flight_time_s = 30.0;
  s.mission.end_m = {200.0, 100.0, 50.0};  // 308 m in 30 s < V_max T
  const SlotScorer scorer(MakeWorld(s));
  Plan plan = DirectPathPlan(s);
  plan.rows[1].w = 0.5 * EveMrtBeam(s, plan.rows[1].q_m, Eigen::Vector3d::Zero());
  AngleBlockOptions o;
  o.max_iterations = 200;
  o.tolerance = 0.0;
  const Plan out = OptimizeAngles(scorer, plan, o);
  const double start = ScorePlanByBound(scorer, plan).see_bit_per_hz_per_j;
  const double got = ScorePlanByBound(scorer, out).see_bit_per_hz_per_j;
  double grid_best = 0.0;
  Plan probe = out;
  for (double x = -0.1; x <= 0.15; x += 0.0005) {
    for (double z = 0.05; z <= 0.2; z += 0.0005) {
      probe.rows[1].phi_rad = {x, 0.0, z};
      grid_best = std::max(grid_best, ScorePlanByBound(scorer, probe).see_bit_per_hz_per_j);
    }
  }
  EXPECT_GT(got, start);
  EXPECT_GE((got - start) / (grid_best - start), 0.99) << got << " vs grid " << grid_best;
}

}  // namespace
}  // namespace uavsec
