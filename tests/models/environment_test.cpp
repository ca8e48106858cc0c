#include "models/environment.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

// A 10 m x 10 m building, 20 m tall, on [0, 10] x [0, 10].
EnvironmentParams OneBox() {
  EnvironmentParams p;
  p.resolution_m = 0.5;
  p.boxes.push_back({{0.0, 0.0}, {10.0, 10.0}, 20.0});
  return p;
}

TEST(EnvironmentTest, ARayThroughABoxIsBlockedAndOneBesideOrAboveIsNot) {
  const Environment env(OneBox());
  EXPECT_FALSE(env.empty());
  // 20 x 20 x 40 voxels of 0.5 m.
  EXPECT_EQ(env.occupied_voxels(), 20 * 20 * 40);
  EXPECT_TRUE(env.Blocked({-20, 5, 5}, {30, 5, 5}));     // straight through
  EXPECT_FALSE(env.Blocked({-20, 12, 5}, {30, 12, 5}));  // 2 m beside the wall
  EXPECT_FALSE(env.Blocked({-20, 5, 25}, {30, 5, 25}));  // 5 m above the roof
  EXPECT_TRUE(env.Blocked({-20, -20, 15}, {30, 30, 15}));  // the diagonal
  // Symmetric: blocked either way.
  EXPECT_TRUE(env.Blocked({30, 5, 5}, {-20, 5, 5}));
  // Through it, the ray crosses 10 m of building out of 50 m.
  EXPECT_NEAR(env.OccupiedLength_m({-20, 5.25, 5.25}, {30, 5.25, 5.25}), 10.0, 0.5);
}

TEST(EnvironmentTest, LinkLossIsFixedPerBlockedLinkOrPerMetre) {
  EnvironmentParams p = OneBox();
  p.blocked_loss_db = 20.0;
  const Environment fixed(p);
  EXPECT_DOUBLE_EQ(fixed.LinkPowerFactor({-20, 5, 5}, {30, 5, 5}), 0.01);  // 20 dB
  EXPECT_DOUBLE_EQ(fixed.LinkPowerFactor({-20, 12, 5}, {30, 12, 5}), 1.0);
  p.loss_db_per_m = 1.0;
  const Environment per_metre(p);
  const double length = per_metre.OccupiedLength_m({-20, 5.25, 5.25}, {30, 5.25, 5.25});
  EXPECT_DOUBLE_EQ(per_metre.LinkPowerFactor({-20, 5.25, 5.25}, {30, 5.25, 5.25}), std::pow(10.0, -length / 10.0));
}

TEST(EnvironmentTest, CylindersAndCollisions) {
  EnvironmentParams p;
  p.resolution_m = 0.5;
  p.cylinders.push_back({{50.0, 0.0}, 5.0, 30.0});
  const Environment env(p);
  EXPECT_TRUE(env.Blocked({40, 0, 10}, {60, 0, 10}));
  EXPECT_FALSE(env.Blocked({40, 6, 10}, {60, 6, 10}));  // a metre outside the radius
  EXPECT_TRUE(env.InCollision({50, 0, 10}, 0.0));        // inside
  EXPECT_FALSE(env.InCollision({50, 10, 10}, 2.0));      // 5 m from the wall, 2 m radius
  EXPECT_TRUE(env.InCollision({50, 10, 10}, 6.0));       // 6 m radius reaches it
  Eigen::Vector3d first;
  EXPECT_TRUE(env.SegmentCollision({0, 0, 10}, {100, 0, 10}, 1.0, &first));
  EXPECT_NEAR(first.x(), 44.0, 1.0);  // wall at x = 45, 1 m radius (+ half a voxel diagonal)
  EXPECT_FALSE(env.SegmentCollision({0, 0, 40}, {100, 0, 40}, 5.0));  // over the top
}

TEST(EnvironmentTest, NoObstaclesMeansLineOfSightEverywhere) {
  const Environment env(EnvironmentParams{});
  EXPECT_TRUE(env.empty());
  EXPECT_FALSE(env.Blocked({-100, 0, 50}, {150, 100, 0}));
  EXPECT_EQ(env.LinkPowerFactor({-100, 0, 50}, {150, 100, 0}), 1.0);
  EXPECT_FALSE(env.InCollision({0, 0, 0}, 100.0));
}

TEST(EnvironmentTest, BadParamsAreNamed) {
  EnvironmentParams p = OneBox();
  p.boxes[0].height_m = -1.0;
  p.cylinders.push_back({{0, 0}, 0.0, 5.0});
  try {
    p.Validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("boxes[0].height_m = -1"), std::string::npos) << m;
    EXPECT_NE(m.find("cylinders[0].radius_m = 0"), std::string::npos) << m;
  }
  EXPECT_NO_THROW(EnvironmentParams{}.Validate());
}

}  // namespace
}  // namespace uavsec
