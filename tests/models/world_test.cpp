#include "models/world.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "models/plan.hpp"
#include "planners/direct_path.hpp"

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

}  // namespace
}  // namespace uavsec
