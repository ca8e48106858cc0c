#include "planners/registry.hpp"

#include <algorithm>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

TEST(RegistryTest, TableIsSortedAndEveryNameBuilds) {
  const auto planners = BuiltInPlanners();
  ASSERT_FALSE(planners.empty());
  EXPECT_TRUE(std::is_sorted(planners.begin(), planners.end(),
                             [](const PlannerEntry& a, const PlannerEntry& b) { return a.name < b.name; }));
  for (const PlannerEntry& e : planners) {
    const auto p = MakeBuiltInPlanner(e.name);
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(p->name(), e.name);
  }
}

TEST(RegistryTest, UnknownNameListsTheValidOnes) {
  try {
    MakeBuiltInPlanner("nope");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown planner 'nope'; built-in planners: direct, eve-oriented, fixed-antenna, proposed, robust, straight"), std::string::npos);
  }
}

TEST(RegistryTest, BadOptionsNameThePlanner) {
  try {
    MakeBuiltInPlanner("straight", {{"beam", "sideways"}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "planner 'straight': option beam=sideways (valid: zero, eve)");
  }
  EXPECT_THROW(MakeBuiltInPlanner("straight", {{"speed", "3"}}), std::invalid_argument);
}

}  // namespace
}  // namespace uavsec
