#include "models/plan.hpp"

#include <algorithm>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "planners/direct_path.hpp"

namespace uavsec {
namespace {

std::vector<std::string> Constraints(const std::vector<PlanViolation>& v) {
  std::vector<std::string> out;
  for (const auto& x : v) out.push_back(x.constraint + "@" + std::to_string(x.row));
  return out;
}

TEST(PlanTest, DirectPlanIsValid) {
  const Scenario s = PaperScenario();
  EXPECT_TRUE(FindPlanViolations(MakeWorld(s), DirectPathPlan(s)).empty());
}

TEST(PlanTest, EveryViolatedConstraintIsNamedWithItsRow) {
  const Scenario s = PaperScenario();
  Plan p = DirectPathPlan(s);
  p.rows[0].q_m.x() += 1.0;                 // endpoint (slot 1 is then 9 m: no speed issue)
  p.rows[5].q_m.y() += 20.0;                // speed in slots 5 and 6
  p.rows[7].q_m.z() = 49.0;                 // altitude
  p.rows[8].phi_rad.x() = 1.0;              // fine: 1 rad < omega_x dt = pi rad
  p.rows[9].phi_rad.z() = -3.5;             // angle range; rate 3.5 > pi in slots 9 and 10
  p.rows[11].w.setConstant({0.5, 0.5});     // |w| = sqrt(16 * 0.5) > 1
  p.rows[12].t_s = 3.0;                     // time
  p.rows[13].phi_rad.y() = 0.2;             // phi_y
  const auto v = Constraints(FindPlanViolations(MakeWorld(s), p));
  for (const char* expected : {"endpoint@0", "speed@5", "speed@6", "altitude@7", "angle_range@9",
                               "angle_rate@9", "angle_rate@10", "beam_norm@11", "time@12", "phi_y@13"}) {
    EXPECT_NE(std::find(v.begin(), v.end(), expected), v.end()) << expected;
  }
  // phi_x = 1 rad is inside the box and reachable in one 1 s slot at pi rad/s.
  EXPECT_EQ(std::count(v.begin(), v.end(), "angle_rate@8"), 0);
  EXPECT_EQ(std::count(v.begin(), v.end(), "speed@1"), 0);
  EXPECT_EQ(v.size(), 10u) << FormatViolations(FindPlanViolations(MakeWorld(s), p));
}

TEST(PlanTest, WrongShapeIsReportedAlone) {
  const Scenario s = PaperScenario();
  Plan p = DirectPathPlan(s);
  p.rows.pop_back();
  const auto v = FindPlanViolations(MakeWorld(s), p);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].constraint, "shape");
}

TEST(PlanTest, RowZeroMustStartAtTheInitialOrientation) {
  Scenario s = PaperScenario();
  s.initial_angles_rad = {0.2, 0.0, 0.0};
  const Plan p = DirectPathPlan(s);
  EXPECT_TRUE(FindPlanViolations(MakeWorld(s), p).empty());
  const auto v = Constraints(FindPlanViolations(MakeWorld(PaperScenario()), p));
  EXPECT_NE(std::find(v.begin(), v.end(), "initial_angles@0"), v.end());
}

TEST(PlanTest, ToleranceEdgesHold) {
  const Scenario s = PaperScenario();
  Plan p = DirectPathPlan(s);
  p.rows[40].q_m.x() += 0.9e-6;  // within 1e-6 m of q_F
  p.rows[3].phi_rad.x() = std::numbers::pi / 2 + 0.5e-12;
  p.rows[2].phi_rad.x() = p.rows[3].phi_rad.x() - 1.0;  // angle steps within pi
  p.rows[1].phi_rad.x() = 0.5;
  p.rows[4].phi_rad.x() = 0.6;
  p.rows[5].phi_rad.x() = 0.0;
  EXPECT_TRUE(FindPlanViolations(MakeWorld(s), p).empty()) << FormatViolations(FindPlanViolations(MakeWorld(s), p));
  p.rows[40].q_m.x() += 0.2e-6;
  EXPECT_FALSE(FindPlanViolations(MakeWorld(s), p).empty());
}

}  // namespace
}  // namespace uavsec

namespace uavsec {
namespace {

TEST(PlanCollisionTest, APlanThroughABuildingIsReportedAtTheSegmentThatEntersIt) {
  // The direct path flies y = 0 at 50 m, 10 m per slot from x = -100: a
  // 70 m tower over x in [40, 60] is entered between q[13] (x = 30) and
  // q[14] (x = 40), within the 5 m safety radius already from x ~ 34.
  Scenario s = PaperScenario();
  s.environment.boxes.push_back({{40.0, -10.0}, {60.0, 10.0}, 70.0});
  const Plan plan = DirectPathPlan(s);
  const std::vector<PlanViolation> v = FindPlanViolations(MakeWorld(s), plan);
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v.front().constraint, "collision");
  EXPECT_EQ(v.front().row, 14);
  EXPECT_NE(v.front().detail.find("q[13] -> q[14] comes within safety_radius_m = 5 m"), std::string::npos)
      << v.front().detail;
  for (const PlanViolation& x : v) EXPECT_EQ(x.constraint, "collision");  // nothing else is wrong
  // Rows 14..17 collide (segments from x = 30 to 70 m: the last starts at
  // 60 m, within 5 m + half a voxel diagonal of the tower's far side).
  EXPECT_EQ(v.size(), 4u) << FormatViolations(v);

  // The same tower 20 m beside the path, and a 30 m block under it: clear.
  Scenario beside = PaperScenario();
  beside.environment.boxes.push_back({{40.0, 20.0}, {60.0, 40.0}, 70.0});
  beside.environment.boxes.push_back({{100.0, -10.0}, {120.0, 10.0}, 30.0});
  EXPECT_TRUE(FindPlanViolations(MakeWorld(beside), DirectPathPlan(beside)).empty());
}

TEST(PlanCollisionTest, PathsAreCheckedBetweenTheirPointsNotOnlyAtThem) {
  Scenario s = PaperScenario();
  s.environment.boxes.push_back({{40.0, -10.0}, {60.0, 10.0}, 70.0});
  // Both ends 20 m clear of the tower, the segment through it.
  const auto c = FirstPathCollision(MakeWorld(s), {{0.0, 0.0, 50.0}, {20.0, 0.0, 50.0}, {80.0, 0.0, 50.0}});
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->segment, 1);
  EXPECT_GT(c->point_m.x(), 30.0);  // first point within 5 m (+ half a voxel diagonal) of x = 40
  EXPECT_LT(c->point_m.x(), 40.0);
  EXPECT_FALSE(FirstPathCollision(MakeWorld(PaperScenario()), {{0.0, 0.0, 50.0}, {80.0, 0.0, 50.0}}).has_value());
}

}  // namespace
}  // namespace uavsec
