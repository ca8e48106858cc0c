#include "models/validation.hpp"

#include <limits>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

TEST(ValidationTest, NestedCheckersPrefixFieldsAndCollectEveryIssue) {
  std::vector<FieldIssue> issues;
  const FieldChecker root(&issues, "");
  const FieldChecker eve = root.Nested("eve");
  EXPECT_TRUE(eve.NonNegative("radius_m", 0.0));
  EXPECT_FALSE(eve.NonNegative("radius_m", -2.5));
  EXPECT_FALSE(root.Nested("mission").AtLeast("num_slots", 0, 1));
  EXPECT_FALSE(root.Positive("x", std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(root.InRange("a", 2.0, -1.0, 1.0));
  ASSERT_EQ(issues.size(), 4u);
  EXPECT_EQ(issues[0].field, "eve.radius_m");
  EXPECT_EQ(issues[0].value, "-2.5");
  EXPECT_EQ(issues[0].rule, "must be >= 0");
  EXPECT_EQ(issues[1].field, "mission.num_slots");
  EXPECT_EQ(issues[1].rule, "must be >= 1");
  EXPECT_EQ(issues[2].rule, "must be a finite number");
  EXPECT_EQ(issues[3].rule, "must lie in [-1, 1]");
}

TEST(ValidationTest, ThrowsInTheCeresStyleOneLinePerIssue) {
  EXPECT_NO_THROW(ThrowIfIssues("X", {}));
  try {
    ThrowIfIssues("Opts", {{"rtol", "-1", "must be > 0"}, {"n", "0", "must be >= 1"}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "Invalid configuration. Opts::rtol = -1. Violated constraint: must be > 0\n"
                 "Invalid configuration. Opts::n = 0. Violated constraint: must be >= 1");
  }
}

TEST(ValidationTest, FormatIsShortestRoundTrip) {
  EXPECT_EQ(FieldChecker::Format(0.1), "0.1");
  EXPECT_EQ(FieldChecker::Format(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(FieldChecker::Format(28e9), "2.8e+10");  // shortest form, as std::to_chars gives it
}

}  // namespace
}  // namespace uavsec
