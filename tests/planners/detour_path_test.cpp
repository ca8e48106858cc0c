#include "planners/detour_path.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "planners/direct_path.hpp"
#include "tests/models/expect_bug.hpp"

namespace uavsec {
namespace {

// PaperScenario(): q_I = (-100, 0, 50), q_F = (300, 0, 50), N = 40, T = 40 s,
// V_max = 15 m/s, so dt = 1 s and V_max dt = 15 m.
constexpr double kMargin = kDetourMargin_m;

KeepOut Rectangle(double x0, double y0, double x1, double y1) {
  KeepOut k;
  k.kind = KeepOut::Kind::kRectangle;
  k.min_xy_m = {x0, y0};
  k.max_xy_m = {x1, y1};
  return k;
}

KeepOut Disc(double cx, double cy, double r) {
  KeepOut k;
  k.kind = KeepOut::Kind::kDisc;
  k.center_xy_m = {cx, cy};
  k.radius_m = r;
  return k;
}

double PathLength(const Plan& plan) {
  double sum = 0.0;
  for (int n = 1; n <= plan.num_slots(); ++n) sum += (plan.rows[n].q_m - plan.rows[n - 1].q_m).norm();
  return sum;
}

// The properties every detour plan must have: on the mission's endpoints,
// each slot's segment clear of every shape, within V_max, a valid plan.
void ExpectValidDetour(const Scenario& s, const std::vector<KeepOut>& keep_outs, const Plan& plan) {
  ASSERT_EQ(plan.num_slots(), s.mission.num_slots);
  EXPECT_EQ(plan.rows.front().q_m, s.mission.start_m);
  EXPECT_EQ(plan.rows.back().q_m, s.mission.end_m);
  const double step_limit_m = s.mission.max_speed_mps * s.dt_s();
  for (int n = 1; n <= plan.num_slots(); ++n) {
    const Eigen::Vector2d a = plan.rows[n - 1].q_m.head<2>(), b = plan.rows[n].q_m.head<2>();
    for (std::size_t i = 0; i < keep_outs.size(); ++i) {
      EXPECT_FALSE(keep_outs[i].Intersects(a, b)) << "slot " << n << " enters keep-out " << i;
    }
    EXPECT_LE((b - a).norm(), step_limit_m + 1e-9) << "slot " << n;
  }
  const std::vector<PlanViolation> violations = FindPlanViolations(MakeWorld(s), plan);
  EXPECT_TRUE(violations.empty()) << FormatViolations(violations);
}

// Message of the runtime_error DetourPathPlan throws ("" if none).
std::string ErrorOf(const Scenario& s, const std::vector<KeepOut>& keep_outs) {
  try {
    DetourPathPlan(s, keep_outs);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(DetourPathTest, NoKeepOutsIsTheDirectPath) {
  const Scenario s = PaperScenario();
  const Plan direct = DirectPathPlan(s);
  for (const std::vector<KeepOut>& keep_outs :
       {std::vector<KeepOut>{}, std::vector<KeepOut>{Rectangle(100, 20, 140, 60), Disc(0, -50, 10)}}) {
    const Plan detour = DetourPathPlan(s, keep_outs);
    ASSERT_EQ(detour.rows.size(), direct.rows.size());
    for (std::size_t n = 0; n < direct.rows.size(); ++n) {
      EXPECT_EQ(detour.rows[n].t_s, direct.rows[n].t_s);
      EXPECT_EQ(detour.rows[n].q_m, direct.rows[n].q_m);
      EXPECT_EQ(detour.rows[n].phi_rad, direct.rows[n].phi_rad);
      EXPECT_EQ(detour.rows[n].w, direct.rows[n].w);
    }
  }
}

TEST(DetourPathTest, RectangleAcrossTheLineIsPassedAtItsPushedOutCorners) {
  const Scenario s = PaperScenario();
  const std::vector<KeepOut> keep_outs{Rectangle(100, -20, 140, 20)};
  const Plan plan = DetourPathPlan(s, keep_outs);
  ExpectValidDetour(s, keep_outs, plan);
  // By symmetry above or below: (-100, 0) -> (100 - m, 20 + m) ->
  // (140 + m, 20 + m) -> (300, 0).
  const double side_m = 20.0 + kMargin;
  const double expected_m = std::hypot(200.0 - kMargin, side_m) + (40.0 + 2.0 * kMargin) +
                            std::hypot(160.0 - kMargin, side_m);
  EXPECT_NEAR(PathLength(plan), expected_m, 1e-9);
  // The corners are waypoints: some row sits on each of them.
  const double y_m = plan.rows[s.mission.num_slots / 2].q_m.y() > 0 ? side_m : -side_m;
  int on_corners = 0;
  for (const PlanRow& row : plan.rows) {
    const Eigen::Vector2d xy = row.q_m.head<2>();
    on_corners += (xy - Eigen::Vector2d(100.0 - kMargin, y_m)).norm() < 1e-12 ||
                  (xy - Eigen::Vector2d(140.0 + kMargin, y_m)).norm() < 1e-12;
  }
  EXPECT_EQ(on_corners, 2);
  for (const PlanRow& row : plan.rows) {
    EXPECT_EQ(row.q_m.z(), s.mission.altitude_m);
    EXPECT_TRUE(row.w.isZero(0));
    EXPECT_EQ(row.phi_rad, s.initial_angles_rad);
  }
}

// Tangent from a to the circle, arc around it, tangent to b: the shortest
// path around a disc of radius r whose interior the segment a -> b crosses.
double TangentArcLength(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, double r) {
  const double da = (a - c).norm(), db = (b - c).norm();
  const double angle = std::acos((a - c).dot(b - c) / (da * db));
  const double arc_rad = angle - std::acos(r / da) - std::acos(r / db);
  return std::sqrt(da * da - r * r) + std::sqrt(db * db - r * r) + r * arc_rad;
}

TEST(DetourPathTest, DiscAcrossTheLineIsPassedWithinThePolygonBound) {
  const Scenario s = PaperScenario();
  const Eigen::Vector2d center(100.0, 0.0);
  const double r_m = 30.0;
  const std::vector<KeepOut> keep_outs{Disc(center.x(), center.y(), r_m)};
  const Plan plan = DetourPathPlan(s, keep_outs);
  ExpectValidDetour(s, keep_outs, plan);
  // The polygon contains the disc and lies inside its circumcircle, so the
  // path around it lies between the paths around these two circles.
  const Eigen::Vector2d a(-100.0, 0.0), b(300.0, 0.0);
  const double circumradius_m = r_m / std::cos(std::numbers::pi / kDetourDiscSides) + kMargin;
  const double length_m = PathLength(plan);
  EXPECT_GT(length_m, TangentArcLength(a, b, center, r_m));
  EXPECT_LE(length_m, TangentArcLength(a, b, center, circumradius_m) + 1e-9);
}

TEST(DetourPathTest, WallWithAGapIsCrossedThroughTheGap) {
  const Scenario s = PaperScenario();
  // A wall at x in [100, 120] from y = -200 to 200, open for y in (10, 30).
  const std::vector<KeepOut> keep_outs{Rectangle(100, -200, 120, 10), Rectangle(100, 30, 120, 200)};
  const Plan plan = DetourPathPlan(s, keep_outs);
  ExpectValidDetour(s, keep_outs, plan);
  // Over the top corners of the lower part, not around either end.
  const double y_m = 10.0 + kMargin;
  const double expected_m =
      std::hypot(200.0 - kMargin, y_m) + (20.0 + 2.0 * kMargin) + std::hypot(180.0 - kMargin, y_m);
  EXPECT_NEAR(PathLength(plan), expected_m, 1e-9);
  for (const PlanRow& row : plan.rows) EXPECT_LT(std::abs(row.q_m.y()), 30.0);
}

TEST(DetourPathTest, EndpointInsideAShapeIsNamed) {
  const Scenario s = PaperScenario();
  const std::string start = ErrorOf(s, {Disc(0, 100, 5), Rectangle(-110, -10, -90, 10)});
  EXPECT_NE(start.find("q_I"), std::string::npos) << start;
  EXPECT_NE(start.find("keep-out 1 (rectangle x in [-110, -90] m, y in [-10, 10] m)"), std::string::npos) << start;
  const std::string end = ErrorOf(s, {Disc(300, 0, 5)});
  EXPECT_NE(end.find("q_F"), std::string::npos) << end;
  EXPECT_NE(end.find("keep-out 0 (disc, center (300, 0) m, radius 5 m)"), std::string::npos) << end;
}

TEST(DetourPathTest, DetourLongerThanTheReachIsAnError) {
  const Scenario s = PaperScenario();
  // Around either end of the wall is about 731 m; V_max T = 600 m.
  const std::string error = ErrorOf(s, {Rectangle(100, -300, 120, 300)});
  EXPECT_NE(error.find("longer than V_max T"), std::string::npos) << error;
  EXPECT_NE(error.find("600 m"), std::string::npos) << error;
  EXPECT_NE(error.find("mission.max_speed_mps"), std::string::npos) << error;
}

TEST(DetourPathTest, EnclosedStartHasNoPath) {
  const Scenario s = PaperScenario();
  // Four overlapping walls around q_I = (-100, 0).
  const std::vector<KeepOut> ring{Rectangle(-120, 15, -80, 25), Rectangle(-120, -25, -80, -15),
                                  Rectangle(-125, -25, -115, 25), Rectangle(-85, -25, -75, 25)};
  const std::string error = ErrorOf(s, ring);
  EXPECT_NE(error.find("no collision-free path"), std::string::npos) << error;
}

TEST(DetourPathTest, MoreLegsThanSlotsIsAnError) {
  Scenario s = PaperScenario();
  s.mission.num_slots = 2;  // the detour around the rectangle has 3 legs
  const std::string error = ErrorOf(s, {Rectangle(100, -20, 140, 20)});
  EXPECT_NE(error.find("3 legs"), std::string::npos) << error;
  EXPECT_NE(error.find("mission.num_slots"), std::string::npos) << error;
}

TEST(DetourPathTest, RejectsInvalidInput) {
  Scenario s = PaperScenario();
  // Malformed shapes are a caller's bug (FlightKeepOuts makes valid ones) ...
  test_support::ExpectBug([&] { DetourPathPlan(s, {Disc(100, 0, -1)}); });
  test_support::ExpectBug([&] { DetourPathPlan(s, {Rectangle(100, 0, 90, 10)}); });
  // ... an invalid scenario is bad input.
  s.mission.num_slots = 0;
  EXPECT_THROW(DetourPathPlan(s, {}), std::invalid_argument);
}

TEST(DetourSlotSplitTest, ProportionalByLargestRemainder) {
  // Shares 4.4, 3.3, 2.3 of 10: floors 4, 3, 2, the spare slot to 0.4.
  EXPECT_EQ(SplitSlotsAmongLegs({44.0, 33.0, 23.0}, 10, 100.0), (std::vector<int>{5, 3, 2}));
  // A leg shorter than one share still gets a slot; the long leg gives it.
  EXPECT_EQ(SplitSlotsAmongLegs({1.0, 1.0, 10.0}, 4, 5.0), (std::vector<int>{1, 1, 2}));
}

TEST(DetourSlotSplitTest, RebalancesALegRoundedDownOverTheLimit) {
  // Proportional gives {2, 1, 7}: leg 1 would step 1.5 > 1.2; leg 2 can
  // spare a slot (7 / 6 <= 1.2).
  EXPECT_EQ(SplitSlotsAmongLegs({1.5, 1.5, 7.0}, 10, 1.2), (std::vector<int>{2, 2, 6}));
}

TEST(DetourSlotSplitTest, ReportsImpossibleSplits) {
  // At a 1 m step the legs need 2 + 2 + 7 = 11 slots.
  try {
    SplitSlotsAmongLegs({1.5, 1.5, 7.0}, 10, 1.0);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("at least 11 slots"), std::string::npos) << e.what();
  }
  EXPECT_THROW(SplitSlotsAmongLegs({1.0, 1.0, 1.0}, 2, 10.0), std::runtime_error);
  test_support::ExpectBug([] { SplitSlotsAmongLegs({}, 2, 10.0); });
  test_support::ExpectBug([] { SplitSlotsAmongLegs({-1.0}, 2, 10.0); });
}

}  // namespace
}  // namespace uavsec
