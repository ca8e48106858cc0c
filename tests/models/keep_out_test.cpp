#include "models/keep_out.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

namespace uavsec {
namespace {

KeepOut Rect(double x0, double y0, double x1, double y1) {
  KeepOut k;
  k.kind = KeepOut::Kind::kRectangle;
  k.min_xy_m = {x0, y0};
  k.max_xy_m = {x1, y1};
  return k;
}

TEST(KeepOutTest, ShapesByHand) {
  const KeepOut r = Rect(0, 0, 10, 4);
  EXPECT_TRUE(r.Contains({5, 2}));
  EXPECT_FALSE(r.Contains({10, 2}));  // the boundary is outside
  EXPECT_EQ(r.ClosestPoint({13, 8}), Eigen::Vector2d(10, 4));
  EXPECT_EQ(r.ClosestPoint({5, -3}), Eigen::Vector2d(5, 0));
  EXPECT_TRUE(r.Intersects({-5, 2}, {15, 2}));   // straight through
  EXPECT_FALSE(r.Intersects({-5, 5}, {15, 5}));  // above it
  EXPECT_FALSE(r.Intersects({-5, 4}, {15, 4}));  // along its edge: not inside
  EXPECT_TRUE(r.Intersects({-1, -1}, {11, 5}));  // the diagonal

  KeepOut d;
  d.kind = KeepOut::Kind::kDisc;
  d.center_xy_m = {0, 0};
  d.radius_m = 5;
  EXPECT_TRUE(d.Contains({3, 3}));
  EXPECT_FALSE(d.Contains({4, 4}));
  EXPECT_NEAR((d.ClosestPoint({10, 0}) - Eigen::Vector2d(5, 0)).norm(), 0.0, 1e-15);
  EXPECT_TRUE(d.Intersects({-10, 4}, {10, 4}));   // passes 4 m from the center
  EXPECT_FALSE(d.Intersects({-10, 6}, {10, 6}));  // 6 m
  EXPECT_FALSE(d.Intersects({6, -10}, {6, 10}));
}

TEST(KeepOutTest, BuildingsInTheFlightLevelAreGrownBySafetyAndHalfAVoxelDiagonal) {
  EnvironmentParams p;
  p.resolution_m = 1.0;
  p.boxes = {{{40, -10}, {60, 10}, 70.0},   // above the 50 m flight level
             {{100, -10}, {120, 10}, 44.5},  // 44.5 > 50 - 5 - 0.866: in the way
             {{200, -10}, {220, 10}, 44.0}}; // below it: flown over
  p.cylinders = {{{300, 0}, 6.0, 60.0}};
  const Environment env(p);
  const std::vector<KeepOut> k = FlightKeepOuts(env, 50.0, 5.0);
  ASSERT_EQ(k.size(), 3u);
  const double g = 5.0 + std::sqrt(3.0) / 2.0;
  EXPECT_DOUBLE_EQ(k[0].min_xy_m.x(), 40 - g);
  EXPECT_DOUBLE_EQ(k[0].max_xy_m.y(), 10 + g);
  EXPECT_DOUBLE_EQ(k[1].min_xy_m.x(), 100 - g);
  EXPECT_EQ(k[2].kind, KeepOut::Kind::kDisc);
  EXPECT_DOUBLE_EQ(k[2].radius_m, 6 + g);
  // Outside every grown shape the map's own check finds no collision, just
  // inside one it may: the growth is the map's conservative margin.
  EXPECT_FALSE(env.InCollision({40 - g - 1e-6, 0, 50}, 5.0));
  EXPECT_TRUE(env.InCollision({40 - 5.0 + 0.2, 0, 50}, 5.0));
}

TEST(KeepOutTest, ALoadedMapsVoxelsInTheFlightLevelBecomeGrownSquares) {
  // A loaded map with a 3 x 1 voxel bar at z in [49, 50] and a voxel at 10 m.
  octomap::OcTree tree(1.0);
  for (double x : {0.5, 1.5, 2.5}) tree.updateNode(octomap::point3d(x, 0.5, 49.5), true);
  tree.updateNode(octomap::point3d(10.5, 0.5, 10.5), true);
  EnvironmentParams p;
  p.map_file = "loaded.bt";  // read by sim/map_io in real use; here handed over directly
  const Environment env(p, &tree);
  const std::vector<KeepOut> k = FlightKeepOuts(env, 50.0, 5.0);
  ASSERT_EQ(k.size(), 3u);  // one square per column of the bar, nothing for the low voxel
  const double g = 5.0 + std::sqrt(3.0) / 2.0;
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(k[i].kind, KeepOut::Kind::kRectangle);
    EXPECT_DOUBLE_EQ(k[i].min_xy_m.x(), i - g);
    EXPECT_DOUBLE_EQ(k[i].max_xy_m.x(), i + 1 + g);
    EXPECT_DOUBLE_EQ(k[i].min_xy_m.y(), -g);
  }
}

}  // namespace
}  // namespace uavsec
