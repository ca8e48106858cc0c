#include "models/world.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "models/keep_out.hpp"
#include "models/plan.hpp"
#include "planners/direct_path.hpp"
#include "tests/models/expect_bug.hpp"

namespace uavsec {
namespace {

Scenario WithTower() {
  Scenario s = PaperScenario();
  s.environment.boxes.push_back({{40.0, -10.0}, {60.0, 10.0}, 70.0});  // across the straight path
  return s;
}

TEST(WorldTest, OpenGroundHasNoMap) {
  const World w = MakeWorld(PaperScenario());
  EXPECT_EQ(w.environment(), nullptr);
  EXPECT_EQ(w.scenario().name, "paper");
}

TEST(WorldTest, TheMapIsBuiltOnceAndSharedByCopies) {
  const World w = MakeWorld(WithTower());
  ASSERT_NE(w.environment(), nullptr);
  EXPECT_GT(w.environment()->occupied_voxels(), 0);
  const World copy = w;  // NOLINT: the copy is what is tested
  EXPECT_EQ(copy.environment(), w.environment());
  EXPECT_EQ(&copy.scenario(), &w.scenario());
}

TEST(WorldTest, EditingTheScenarioAfterwardsCannotLeaveAStaleMap) {
  // What a sweep over cities does: edit the scenario, make a new world. The
  // first world keeps its own scenario and map; the second sees the edit.
  Scenario s = WithTower();
  const World before = MakeWorld(s);
  s.environment.boxes.clear();
  const World after = MakeWorld(s);
  EXPECT_EQ(before.scenario().environment.boxes.size(), 1u);
  EXPECT_FALSE(FindPlanViolations(before, DirectPathPlan(s)).empty());  // the tower is in the way
  EXPECT_EQ(after.environment(), nullptr);
  EXPECT_TRUE(FindPlanViolations(after, DirectPathPlan(s)).empty());
}

TEST(WorldTest, WithScenarioSharesTheMapAndRefusesAnotherEnvironment) {
  const World w = MakeWorld(WithTower());
  Scenario moved = w.scenario();
  moved.eve.nominal_position_m = {100.0, 20.0, 0.0};
  const World believed = w.WithScenario(moved);
  EXPECT_EQ(believed.environment(), w.environment());  // not rebuilt
  EXPECT_EQ(believed.scenario().eve.nominal_position_m.y(), 20.0);
  EXPECT_EQ(w.scenario().eve.nominal_position_m, PaperScenario().eve.nominal_position_m);

  Scenario other = w.scenario();
  other.environment.boxes[0].height_m = 80.0;
  try {
    (void)w.WithScenario(other);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    FAIL() << "a caller's bug read as bad input: " << e.what();
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("changes `environment`"), std::string::npos) << e.what();
  }
  Scenario invalid = w.scenario();
  invalid.eve.radius_m = -1.0;
  EXPECT_THROW((void)w.WithScenario(invalid), std::invalid_argument);
}

TEST(WorldTest, AnInvalidScenarioMakesNoWorld) {
  Scenario s = PaperScenario();
  s.mission.num_slots = 0;
  try {
    (void)MakeWorld(s);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mission.num_slots"), std::string::npos) << e.what();
  }
}

TEST(WorldTest, AMapFileThatWasNeverReadIsNamed) {
  Scenario s = PaperScenario();
  s.environment.map_file = "city.bt";
  try {
    (void)MakeWorld(s);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    FAIL() << "a caller's bug (the map file was never read) read as bad input: " << e.what();
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("environment.map_file 'city.bt' is not loaded"), std::string::npos) << e.what();
  }
}

TEST(WorldTest, ATreeForAScenarioWithoutAMapFileIsABug) {
  // Its voxels would be in the map but in no keep-out, and no scenario key
  // would describe them.
  octomap::OcTree tree(1.0);
  tree.updateNode(octomap::point3d(50.0f, 0.0f, 40.0f), true);
  test_support::ExpectBug([&] { (void)MakeWorld(PaperScenario(), &tree); });
}

TEST(WorldTest, KeepOutsAreComputedWithTheWorldAndFollowTheAltitude) {
  const World w = MakeWorld(WithTower());
  const Scenario& s = w.scenario();
  const std::vector<KeepOut> expected =
      FlightKeepOuts(*w.environment(), s.mission.altitude_m, s.environment.safety_radius_m);
  ASSERT_EQ(w.keep_outs().size(), 1u);  // the tower's grown footprint
  EXPECT_EQ(w.keep_outs()[0].min_xy_m, expected[0].min_xy_m);
  EXPECT_EQ(w.keep_outs()[0].max_xy_m, expected[0].max_xy_m);
  const World copy = w;  // NOLINT: the copy is what is tested
  EXPECT_EQ(&copy.keep_outs(), &w.keep_outs());  // shared, not recomputed

  Scenario moved = s;
  moved.eve.nominal_position_m = {100.0, 20.0, 0.0};
  EXPECT_EQ(&w.WithScenario(moved).keep_outs(), &w.keep_outs());

  // Flying at 90 m, 20 m above the 70 m tower, its footprint is no keep-out
  // (90 - 5 m safety - half a voxel diagonal > 70).
  Scenario high = s;
  high.mission.altitude_m = 90.0;
  high.mission.start_m.z() = high.mission.end_m.z() = 90.0;
  const World over = w.WithScenario(high);
  EXPECT_EQ(over.environment(), w.environment());
  EXPECT_TRUE(over.keep_outs().empty());
  EXPECT_TRUE(MakeWorld(PaperScenario()).keep_outs().empty());
}

}  // namespace
}  // namespace uavsec
