#include "models/nearest_name.hpp"

#include <gtest/gtest.h>

namespace uavsec {
namespace {

TEST(NearestNameTest, EditDistanceByHand) {
  EXPECT_EQ(EditDistance("", ""), 0u);
  EXPECT_EQ(EditDistance("abc", ""), 3u);
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);  // k->s, e->i, +g
  EXPECT_EQ(EditDistance("--planner", "--planners"), 1u);
}

TEST(NearestNameTest, OnlyACloseNameIsSuggested) {
  const std::vector<std::string> valid = {"--planners", "--plugin", "--out"};
  EXPECT_EQ(NearestName("--planner", valid), "--planners");
  EXPECT_EQ(NearestName("--plugn", valid), "--plugin");
  EXPECT_EQ(NearestName("--completely-different", valid), "");
  EXPECT_EQ(NearestName("x", {}), "");
}

}  // namespace
}  // namespace uavsec
