#include "models/ray_memo.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <span>
#include <vector>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

// A 20 m block between x = 40 and 60: a node west of it shadows the ground
// east of it, one east of it shadows nothing there.
EnvironmentParams Block(double loss_db_per_m = 0.0) {
  EnvironmentParams p;
  p.resolution_m = 1.0;
  p.blocked_loss_db = 20.0;
  p.loss_db_per_m = loss_db_per_m;
  p.boxes.push_back({{40.0, -10.0}, {60.0, 10.0}, 20.0});
  return p;
}

// Ends on the shadow's edge (the ray over the block's top edge at x = 60),
// each asked again and moved within a float's spacing, from nodes taken in
// turn (the first one's with its link map): the memo gives each the ray's
// factor, and answers many from memory.
TEST(RayMemoTest, EveryFactorIsTheRaysOnShadowEdgesFromNodesInTurn) {
  const Environment env(Block());
  const std::vector<Eigen::Vector3d> nodes = {{0.0, 0.0, 40.0}, {0.0, 0.5, 40.0}, {10.0, -3.0, 35.0}};
  // The first node's map over its shadow's edge (x = 120), with the near
  // columns of its undecided cells: the memo in front of the map's rays.
  const LinkFactorMap map(env, nodes[0], {120.0, 0.0}, 20.0, 1.0, LinkFactorMap::Near::kEager);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RayMemo memo;
  int blocked = 0, n = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d& node = nodes[static_cast<std::size_t>(i) % nodes.size()];
    // The top edge x = 60, z = 20 seen from the node lands at x = node.x +
    // (60 - node.x) node.z / (node.z - 20) on the ground.
    const double edge_x = node.x() + (60.0 - node.x()) * node.z() / (node.z() - 20.0);
    const double x = edge_x + 1e-4 * (u(rng) - 0.5), y = 8.0 * (u(rng) - 0.5);
    for (int again = 0; again < 3; ++again) {
      const double x2 = x + (again == 0 ? 0.0 : 2e-6 * (u(rng) - 0.5));
      const double want = env.LinkPowerFactor(node, Eigen::Vector3d(x2, y, 0.0));
      ASSERT_EQ(memo.Factor(env, i % 3 == 0 ? &map : nullptr, node, x2, y), want) << "node " << node.transpose() << ", x " << x2;
      blocked += want < 1.0;
      ++n;
    }
  }
  EXPECT_GT(blocked, n / 10);
  EXPECT_LT(blocked, n - n / 10);
  EXPECT_GT(memo.hits(), n / 4);
  EXPECT_GT(memo.rays(), n / 4);
  // The first node's edge points lie in the map's undecided cells.
  std::span<const std::uint32_t> near;
  EXPECT_TRUE(map.NearColumnsOf(env, 120.0, 0.0, 0.0, near));
}

// The node is part of the key: one ground point, blocked from the west and
// clear from the east, asked from both in turn.
TEST(RayMemoTest, TheSamePointFromAnotherNodeIsAnotherRay) {
  const Environment env(Block());
  const Eigen::Vector3d west(0.0, 0.0, 30.0), east(120.0, 0.0, 30.0);
  const double x = 70.0, y = 0.0;
  ASSERT_LT(env.LinkPowerFactor(west, Eigen::Vector3d(x, y, 0.0)), 1.0);
  ASSERT_EQ(env.LinkPowerFactor(east, Eigen::Vector3d(x, y, 0.0)), 1.0);
  RayMemo memo;
  for (int k = 0; k < 4; ++k) {
    EXPECT_LT(memo.Factor(env, nullptr, west, x, y), 1.0) << k;
    EXPECT_EQ(memo.Factor(env, nullptr, east, x, y), 1.0) << k;
  }
  EXPECT_EQ(memo.rays(), 8);  // one slot for the point: each node's ray evicts the other's
}

// With a per-metre loss the factor depends on the ends' distance in double:
// no answer from memory.
TEST(RayMemoTest, APerMetreLossCastsEveryRay) {
  const Environment env(Block(0.5));
  const Eigen::Vector3d node(0.0, 0.0, 30.0);
  RayMemo memo;
  for (int k = 0; k < 5; ++k) {
    const double x = 70.0 + 1e-7 * k;
    EXPECT_EQ(memo.Factor(env, nullptr, node, x, 0.0), env.LinkPowerFactor(node, Eigen::Vector3d(x, 0.0, 0.0)));
  }
  EXPECT_EQ(memo.hits(), 0);
  EXPECT_EQ(memo.rays(), 5);
}

}  // namespace
}  // namespace uavsec
