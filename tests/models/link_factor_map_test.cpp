#include "models/link_factor_map.hpp"

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>
#include <span>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

// urban.yaml's buildings (scenarios/urban.yaml), 1 m voxels, 20 dB per blocked link.
EnvironmentParams Urban() {
  EnvironmentParams p;
  p.resolution_m = 1.0;
  p.blocked_loss_db = 20.0;
  p.boxes.push_back({{40.0, -15.0}, {70.0, 15.0}, 70.0});
  p.boxes.push_back({{130.0, 35.0}, {190.0, 48.0}, 30.0});
  p.boxes.push_back({{105.0, 135.0}, {120.0, 160.0}, 25.0});
  p.cylinders.push_back({{230.0, -8.0}, 6.0, 60.0});
  return p;
}

struct Counts {
  int inside{0}, known{0}, clear{0}, blocked{0};
};

// The map's promise over random points of its raster and just beyond it:
// wherever it knows the factor, the ray gives the same number, bit for bit;
// outside the raster it claims nothing.
Counts CheckAgainstTheRay(const Environment& env, const LinkFactorMap& map, const Eigen::Vector2d& center,
                          double half, int samples, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-half - 5.0, half + 5.0);
  Counts c;
  for (int k = 0; k < samples; ++k) {
    const double x = center.x() + u(rng), y = center.y() + u(rng);
    const bool in_raster = std::abs(x - center.x()) < half && std::abs(y - center.y()) < half;
    c.inside += in_raster;
    double f = -1.0;
    if (!map.Lookup(x, y, f)) continue;
    const double ray = env.LinkPowerFactor(map.node(), {x, y, 0.0});
    EXPECT_EQ(f, ray) << "node " << map.node().transpose() << ", point " << x << ", " << y;
    EXPECT_EQ(map.Factor(env, x, y), ray);
    EXPECT_TRUE(in_raster) << x << ", " << y;
    ++c.known;
    c.clear += f == 1.0;
    c.blocked += f != 1.0;
  }
  return c;
}

TEST(LinkFactorMapTest, AKnownFactorIsTheRaysAndNearlyEveryCellIsKnown) {
  const Environment env(Urban());
  const Eigen::Vector2d center(150.0, 100.0);
  const double half = 60.0;
  // The UAV south of the 30 m block (much of the disk behind it), north of
  // it, above the tower, at q_I and q_F; and the BS.
  const Eigen::Vector3d nodes[] = {{160.0, 20.0, 50.0}, {100.0, 60.0, 50.0}, {55.0, 0.0, 80.0},
                                   {-100.0, 0.0, 50.0}, {300.0, 0.0, 50.0},  {0.0, 0.0, 12.5}};
  for (const Eigen::Vector3d& node : nodes) {
    const LinkFactorMap map(env, node, center, half, 0.5);
    EXPECT_EQ(map.cells_per_side(), 256);  // 120 m / 0.5 m, rounded up to a power of two
    EXPECT_LE(map.cell_m(), 0.5);
    const Counts c = CheckAgainstTheRay(env, map, center, half, 40000, 7);
    // Unknown cells are those a shadow's edge crosses, or where the rays
    // graze a roof (above the tower). Measured at 0.5 m cells: 90 % known
    // from above the tower, 95 - 98.5 % from the others.
    EXPECT_GT(c.known, 0.85 * c.inside) << "node " << node.transpose();
    EXPECT_NEAR(map.clear_fraction() + map.blocked_fraction(), static_cast<double>(c.known) / c.inside, 0.02);
  }
  // South of the 30 m block most of the disk is in its shadow: proven blocked.
  const LinkFactorMap behind(env, nodes[0], center, half, 0.5);
  EXPECT_GT(behind.blocked_fraction(), 0.3);
}

TEST(LinkFactorMapTest, APerMetreLossIsOnlyProvenWhereTheLinkIsClear) {
  EnvironmentParams p = Urban();
  p.loss_db_per_m = 0.5;
  const Environment env(p);
  const LinkFactorMap map(env, {160.0, 20.0, 50.0}, {150.0, 100.0}, 60.0, 1.0);
  EXPECT_EQ(map.blocked_fraction(), 0.0);
  EXPECT_GT(map.clear_fraction(), 0.4);
  const Counts c = CheckAgainstTheRay(env, map, {150.0, 100.0}, 60.0, 20000, 8);
  EXPECT_EQ(c.blocked, 0);
  EXPECT_GT(c.clear, 0);
}

TEST(LinkFactorMapTest, CellEdgesAndPointsOutsideTheRaster) {
  const Environment env(Urban());
  const Eigen::Vector3d node(160.0, 20.0, 50.0);
  const LinkFactorMap map(env, node, {150.0, 100.0}, 60.0, 1.0);
  // Points exactly on a cell edge (x on the 1 m lattice) and an ulp either
  // side: whichever cell rounding picks, the ray agrees.
  for (double y = 41.0; y < 159.0; y += 0.37) {
    for (double x : {120.0, std::nextafter(120.0, 0.0), 175.0, std::nextafter(175.0, 200.0)}) {
      double f;
      if (map.Lookup(x, y, f)) {
        EXPECT_EQ(f, env.LinkPowerFactor(node, {x, y, 0.0})) << x << ", " << y;
      }
    }
  }
  double f;
  EXPECT_FALSE(map.Lookup(89.0, 100.0, f));   // west of the raster
  EXPECT_FALSE(map.Lookup(150.0, 160.0, f));  // its far edge belongs to no cell
  EXPECT_FALSE(map.Lookup(std::nan(""), 100.0, f));
  // An empty map, and a city without buildings.
  EXPECT_FALSE(LinkFactorMap().Lookup(150.0, 100.0, f));
  EXPECT_EQ(LinkFactorMap().clear_fraction(), 0.0);
  const Environment none{EnvironmentParams{}};
  const LinkFactorMap open(none, node, {150.0, 100.0}, 60.0, 1.0);
  EXPECT_EQ(open.clear_fraction(), 1.0);
  EXPECT_EQ(open.cell_tests(), 1);  // one test clears the whole square
}

TEST(LinkFactorMapTest, AWallShadowsTheCellsBehindItAndNotThoseBesideOrBefore) {
  EnvironmentParams p;
  p.resolution_m = 0.5;
  p.blocked_loss_db = 10.0;
  p.boxes.push_back({{10.0, -5.0}, {12.0, 5.0}, 20.0});  // a wall east of the node
  const Environment env(p);
  const LinkFactorMap map(env, {0.0, 0.0, 30.0}, {20.0, 0.0}, 16.0, 0.25);
  double f = 0.0;
  ASSERT_TRUE(map.Lookup(20.0, 0.0, f));  // behind the wall
  EXPECT_EQ(f, std::pow(10.0, -1.0));
  EXPECT_TRUE(env.Blocked({0.0, 0.0, 30.0}, {20.0, 0.0, 0.0}));
  ASSERT_TRUE(map.Lookup(20.0, 12.0, f));  // beside it
  EXPECT_EQ(f, 1.0);
  ASSERT_TRUE(map.Lookup(5.0, 0.0, f));  // before it
  EXPECT_EQ(f, 1.0);
  CheckAgainstTheRay(env, map, {20.0, 0.0}, 16.0, 20000, 9);
}

// Random cities (boxes and cylinders of random size and height, random
// nodes): the promise holds and the map is not vacuous.
TEST(LinkFactorMapTest, RandomCitiesAgreeWithTheRay) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int city = 0; city < 12; ++city) {
    EnvironmentParams p;
    p.resolution_m = city % 3 == 0 ? 0.5 : 1.0;
    p.blocked_loss_db = 5.0 + 30.0 * u(rng);
    for (int k = 0; k < 6; ++k) {
      const double x = -60 + 120 * u(rng), y = -60 + 120 * u(rng);
      p.boxes.push_back({{x, y}, {x + 3 + 30 * u(rng), y + 3 + 30 * u(rng)}, 5 + 60 * u(rng)});
    }
    p.cylinders.push_back({{-50 + 100 * u(rng), -50 + 100 * u(rng)}, 2 + 10 * u(rng), 5 + 60 * u(rng)});
    const Environment env(p);
    const Eigen::Vector3d node(-80 + 160 * u(rng), -80 + 160 * u(rng), 10 + 60 * u(rng));
    const LinkFactorMap map(env, node, {0.0, 0.0}, 50.0, 0.5 + u(rng));
    const Counts c = CheckAgainstTheRay(env, map, {0.0, 0.0}, 50.0, 10000, 100 + city);
    EXPECT_GT(c.known, 0.8 * c.inside) << "city " << city;
  }
}

// A map that keeps its undecided cells' near columns gives the ray's factor
// there too (Factor, and the list of a square inside one cell): random
// points, and points on the shadow edges of the buildings' corners, which
// is where the undecided cells are. The decided cells are those of the map
// without lists. A lazy map's lists and factors are the eager map's.
TEST(LinkFactorMapTest, KeptNearColumnsGiveTheRaysFactorInUndecidedCells) {
  const Environment env(Urban());
  const EnvironmentParams p = Urban();
  const Eigen::Vector2d center(150.0, 100.0);
  const double half = 60.0;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-half, half), unit(0.0, 1.0);
  const Eigen::Vector3d nodes[] = {{0.0, 0.0, 12.5}, {160.0, 20.0, 50.0}, {100.0, 60.0, 50.0}, {55.0, 0.0, 80.0}};
  for (const Eigen::Vector3d& node : nodes) {
    const LinkFactorMap plain(env, node, center, half, 2.0), kept(env, node, center, half, 2.0, LinkFactorMap::Near::kEager);
    LinkFactorMap lazy;
    lazy.Rebuild(env, node, center, half, 2.0, LinkFactorMap::Near::kLazy);
    EXPECT_EQ(kept.clear_fraction(), plain.clear_fraction());
    EXPECT_EQ(kept.blocked_fraction(), plain.blocked_fraction());
    EXPECT_EQ(lazy.clear_fraction(), plain.clear_fraction());
    EXPECT_EQ(lazy.blocked_fraction(), plain.blocked_fraction());
    std::vector<Eigen::Vector2d> points;
    for (int k = 0; k < 6000; ++k) points.emplace_back(center.x() + u(rng), center.y() + u(rng));
    for (const BoxObstacle& b : p.boxes) {
      for (const double x : {b.min_xy_m.x(), b.max_xy_m.x()}) {
        for (const double y : {b.min_xy_m.y(), b.max_xy_m.y()}) {
          for (int k = 0; k < 40; ++k) {
            const double z = 0.5 + std::floor(unit(rng) * std::min(b.height_m, node.z() - 1.0));
            const Eigen::Vector2d c(x, y);
            const Eigen::Vector2d g = node.head<2>() + node.z() / (node.z() - z) * (c - node.head<2>());
            points.push_back(g + 1e-3 * (unit(rng) - 0.5) * Eigen::Vector2d(1.0, 1.0));
          }
        }
      }
    }
    int listed = 0;
    for (const Eigen::Vector2d& q : points) {
      const double ray = env.LinkPowerFactor(node, {q.x(), q.y(), 0.0});
      ASSERT_EQ(kept.Factor(env, q.x(), q.y()), ray) << "node " << node.transpose() << ", point " << q.transpose();
      ASSERT_EQ(lazy.Factor(env, q.x(), q.y()), ray) << "node " << node.transpose() << ", point " << q.transpose();
      // A lazy map's list, made on a cell's first use, is the eager one.
      std::span<const std::uint32_t> near;
      const bool lazy_listed = lazy.NearColumnsOf(env, q.x(), q.y(), 0.0, near);
      const std::vector<std::uint32_t> lazy_near(near.begin(), near.end());
      const bool kept_listed = kept.NearColumnsOf(env, q.x(), q.y(), 0.0, near);
      ASSERT_EQ(lazy_listed, kept_listed) << "node " << node.transpose() << ", point " << q.transpose();
      if (!kept_listed) continue;
      ASSERT_EQ(lazy_near, std::vector<std::uint32_t>(near.begin(), near.end()));
      ++listed;
      double f;
      EXPECT_FALSE(plain.Lookup(q.x(), q.y(), f));  // lists only where the map does not decide
      const double r = 1e-3;
      if (!kept.NearColumnsOf(env, q.x(), q.y(), r, near)) continue;
      if (!env.LinkPowerFactorNear(node, {q.x(), q.y(), 0.0}, r, f, &near)) continue;
      for (const double dx : {-r, r}) {
        for (const double dy : {-r, r}) {
          ASSERT_EQ(env.LinkPowerFactor(node, {q.x() + dx, q.y() + dy, 0.0}), f) << "node " << node.transpose();
        }
      }
    }
    EXPECT_GT(listed, 100) << "node " << node.transpose();
  }
}

// OctoMap's keys end at 32768 voxels from the origin, and a ray with an end
// beyond counts as free: a wall at the edge of the range shadows, by the
// geometry, cells that lie beyond it, and the map must not call them
// blocked (it then proves no blockage at all).
TEST(LinkFactorMapTest, NoBlockageIsClaimedBeyondTheOctreesKeyRange) {
  EnvironmentParams p;
  p.resolution_m = 1.0;
  p.blocked_loss_db = 20.0;
  p.boxes.push_back({{32735.0, -20.0}, {32740.0, 20.0}, 40.0});
  const Environment env(p);
  const Eigen::Vector3d node(32720.0, 0.0, 50.0);
  const LinkFactorMap map(env, node, {32770.0, 0.0}, 30.0, 1.0);
  EXPECT_EQ(map.blocked_fraction(), 0.0);
  // Where the ray finds the wall (inside the range) and where it cannot (beyond).
  EXPECT_TRUE(env.Blocked(node, {32760.0, 0.0, 0.0}));
  EXPECT_FALSE(env.Blocked(node, {32790.0, 0.0, 0.0}));
  const Counts c = CheckAgainstTheRay(env, map, {32770.0, 0.0}, 30.0, 20000, 12);
  EXPECT_EQ(c.blocked, 0);
  EXPECT_GT(c.clear, 0);
  // The same wall well inside the range: the cells behind it are proven blocked.
  EnvironmentParams q = p;
  q.boxes[0] = {{35.0, -20.0}, {40.0, 20.0}, 40.0};
  const Environment near(q);
  const LinkFactorMap inside(near, {20.0, 0.0, 50.0}, {70.0, 0.0}, 30.0, 1.0);
  EXPECT_GT(inside.blocked_fraction(), 0.1);
  CheckAgainstTheRay(near, inside, {70.0, 0.0}, 30.0, 20000, 13);
}

TEST(LinkFactorMapTest, BadSizesAreRefused) {
  const Environment env(Urban());
  EXPECT_THROW(LinkFactorMap(env, {0, 0, 0}, {0, 0}, 10, 1), std::invalid_argument);  // node on the ground
  EXPECT_THROW(LinkFactorMap(env, {0, 0, 10}, {0, 0}, 0, 1), std::invalid_argument);
  EXPECT_THROW(LinkFactorMap(env, {0, 0, 10}, {0, 0}, 10, -1), std::invalid_argument);
  EXPECT_THROW(LinkFactorMap(env, {0, 0, 10}, {0, std::nan("")}, 10, 1), std::invalid_argument);
}

}  // namespace
}  // namespace uavsec
