// Over 500 lines: every fast query of the map checked against the plain octree
// walks, sharing one fixture (City, Reference, HardRays); split, each part
// would need its own copy of it.
#include "models/environment.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <span>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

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

TEST(EnvironmentTest, ARayOverABuildingToItsFarSideIsBlockedOneBesideItIsNot) {
  EnvironmentParams p;
  p.resolution_m = 1.0;
  p.boxes.push_back({{0.0, 0.0}, {10.0, 10.0}, 20.0});  // 20 m tall: voxel tops at 20 m
  const Environment env(p);
  EXPECT_DOUBLE_EQ(env.max_top_m(), 20.0);
  // UAV at 50 m, 10 m before the wall, receiver on the ground 10 m beyond
  // the far wall: z(x) = 50 - 5/3 (x + 10) crosses the roof (20 m) at
  // x = 8 and leaves the far wall (x = 10) at 16.7 m.
  EXPECT_TRUE(env.Blocked({-10, 5, 50}, {20, 5, 0}));
  EXPECT_FALSE(env.Blocked({-10, 15, 50}, {20, 15, 0}));  // 5 m beside the wall
  // From 80 m the ray is at 33.3 m over the far wall: clear.
  EXPECT_FALSE(env.Blocked({-10, 5, 80}, {20, 5, 0}));
  // Inside: 2 m x 3.3 m of building = 3.9 m of the 58.3 m ray.
  EXPECT_NEAR(env.OccupiedLength_m({-10, 5, 50}, {20, 5, 0}), std::hypot(2.0, 10.0 / 3.0), 1.0);
  EXPECT_EQ(env.OccupiedLength_m({-10, 15, 50}, {20, 15, 0}), 0.0);
  // The receiver's own voxel does not count: a receiver in the wall's
  // first voxel still sees a transmitter level with it, one a voxel deeper
  // does not.
  EXPECT_FALSE(env.Blocked({-10, 5, 1.5}, {0.5, 5, 1.5}));
  EXPECT_TRUE(env.Blocked({-10, 5, 1.5}, {1.5, 5, 1.5}));
  // Vertical rays: down the wall's outer face is clear, into the roof is not.
  EXPECT_FALSE(env.Blocked({10.5, 5, 50}, {10.5, 5, 0}));
  EXPECT_TRUE(env.Blocked({9.5, 5, 50}, {9.5, 5, 0}));
  // A 5 m safety radius at 50 m over the roof is clear; at 24 m it is not
  // (roof voxel centers at 19.5 m, + 0.87 m half diagonal).
  EXPECT_FALSE(env.InCollision({5, 5, 50}, 5.0));
  EXPECT_TRUE(env.InCollision({5.5, 5.5, 24.0}, 5.0));
  EXPECT_FALSE(env.InCollision({5.5, 5.5, 25.5}, 5.0));
  EXPECT_EQ(Environment(EnvironmentParams{}).max_top_m(), -std::numeric_limits<double>::infinity());
}

// The plain octree walks the fast methods must agree with: OctoMap's ray
// keys searched one by one, and the bbx leaf loop (guarded against a box
// outside the map's range, where OctoMap's iterator is not safe).
octomap::point3d F(const Eigen::Vector3d& v) {
  return octomap::point3d(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
}

struct Reference {
  const octomap::OcTree& tree;
  double res_m;

  // Number of occupied keys of the ray and the ray's size; false when OctoMap refuses it.
  bool Walk(const Eigen::Vector3d& a, const Eigen::Vector3d& b, std::size_t* hit, std::size_t* size) const {
    static octomap::KeyRay ray;
    if (!tree.computeRayKeys(F(a), F(b), ray)) return false;
    *hit = 0;
    for (const octomap::OcTreeKey& k : ray) {
      const octomap::OcTreeNode* n = tree.search(k);
      if (n && tree.isNodeOccupied(n)) ++*hit;
    }
    *size = ray.size();
    return true;
  }
  bool Blocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    std::size_t hit = 0, size = 0;
    return Walk(a, b, &hit, &size) && hit > 0;
  }
  double OccupiedLength_m(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    std::size_t hit = 0, size = 0;
    if (!Walk(a, b, &hit, &size) || size == 0) return 0.0;
    return (b - a).norm() * static_cast<double>(hit) / static_cast<double>(size);
  }
  bool InCollision(const Eigen::Vector3d& p, double radius_m) const {
    const double reach = radius_m + res_m * std::sqrt(3.0) / 2.0;
    const octomap::point3d lo(F(p - Eigen::Vector3d::Constant(reach))), hi(F(p + Eigen::Vector3d::Constant(reach)));
    octomap::OcTreeKey k;
    if (!tree.coordToKeyChecked(lo, k) || !tree.coordToKeyChecked(hi, k)) return false;
    for (auto it = tree.begin_leafs_bbx(lo, hi); it != tree.end_leafs_bbx(); ++it) {
      if (!tree.isNodeOccupied(*it)) continue;
      const octomap::point3d c = it.getCoordinate();
      if ((Eigen::Vector3d(c.x(), c.y(), c.z()) - p).norm() <= radius_m + it.getSize() * std::sqrt(3.0) / 2.0) {
        return true;
      }
    }
    return false;
  }
  bool SegmentCollision(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m,
                        Eigen::Vector3d* first) const {
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * res_m))));
    for (int i = 0; i <= steps; ++i) {
      const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(i) / steps);
      if (InCollision(p, radius_m)) {
        *first = p;
        return true;
      }
    }
    return false;
  }
};

// Boxes and cylinders with edges and roofs off the voxel grid, a thin wall,
// and a loaded map with a bridge (occupied voxels floating 12-14 m over
// the ground) and a coarse 2 m block over a roof.
struct City {
  EnvironmentParams params;
  octomap::OcTree loaded{1.0};
  std::unique_ptr<Environment> env;
  std::vector<double> roofs_m;  // the voxel tops the rays graze

  explicit City(double res_m) {
    params.resolution_m = res_m;
    params.boxes.push_back({{10.3, 12.7}, {30.2, 25.1}, 20.0});
    params.boxes.push_back({{40.0, 40.0}, {55.0, 48.0}, 35.4});
    params.boxes.push_back({{60.0, 55.0}, {61.0, 75.0}, 28.0});  // a wall one voxel thick at 1 m
    params.cylinders.push_back({{70.0, 20.0}, 6.3, 42.0});
    params.cylinders.push_back({{25.0, 60.0}, 4.0, 15.2});
    for (double x = 30.5; x < 40.0; x += 1.0) {
      for (double y = 30.5; y < 33.0; y += 1.0) {
        for (double z = 12.5; z < 14.0; z += 1.0) loaded.setNodeValue(x, y, z, loaded.getClampingThresMaxLog());
      }
    }
    // Eight voxels that OctoMap prunes into one 2 m leaf: [44, 46]^2 x [36, 38],
    // floating a metre over the box's roof (35 m).
    for (double x = 44.5; x < 46.0; x += 1.0) {
      for (double y = 44.5; y < 46.0; y += 1.0) {
        for (double z = 36.5; z < 38.0; z += 1.0) loaded.setNodeValue(x, y, z, loaded.getClampingThresMaxLog());
      }
    }
    loaded.updateInnerOccupancy();
    env = std::make_unique<Environment>(params, &loaded);
    std::set<double> tops;
    for (auto it = env->tree().begin_leafs(); it != env->tree().end_leafs(); ++it) {
      tops.insert(it.getZ() + it.getSize() / 2.0);
    }
    roofs_m.assign(tops.begin(), tops.end());
  }
};

// The outer corners of the city's boxes' footprints (the shadow edges and
// walls the hard rays aim at).
std::vector<Eigen::Vector2d> BoxCorners(const City& city) {
  std::vector<Eigen::Vector2d> corners;
  for (const BoxObstacle& b : city.params.boxes) {
    for (const double x : {b.min_xy_m.x(), b.max_xy_m.x()}) {
      for (const double y : {b.min_xy_m.y(), b.max_xy_m.y()}) corners.emplace_back(x, y);
    }
  }
  return corners;
}

// The ground point on the shadow edge of corner c from node a, where the
// ray over c passes it at height z_at_c (< a.z), and the unit ground vector
// across the edge there.
struct EdgePoint {
  Eigen::Vector2d at, across;
};
EdgePoint ShadowEdge(const Eigen::Vector3d& a, const Eigen::Vector2d& c, double z_at_c) {
  const double s = a.z() / (a.z() - z_at_c);  // the ground at a + s (c - a)
  const Eigen::Vector2d d = c - a.head<2>();
  return {a.head<2>() + s * d, Eigen::Vector2d(-d.y(), d.x()).normalized()};
}

// An apex 5 or 40 m plus up to `spread_m` away, 2 - 72 m high, and a ground
// rectangle 0.2 - 6 m wide somewhere in the city (odd i) or touching a
// box's wall (even i): the hulls of the link maps' cells.
struct Hull {
  Eigen::Vector3d apex;
  Eigen::Vector2d lo, hi;
};
Hull RandomHull(const City& city, int i, double spread_m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double phi = 2.0 * M_PI * u(rng), far = (i % 3 == 0 ? 5.0 : 40.0) + spread_m * u(rng);
  Hull h;
  h.apex = Eigen::Vector3d(35.0 + far * std::cos(phi), 40.0 + far * std::sin(phi), 2.0 + 70.0 * u(rng));
  const BoxObstacle& b = city.params.boxes[static_cast<std::size_t>(u(rng) * 3) % 3];
  h.lo = i % 2 ? Eigen::Vector2d(-10.0 + 100.0 * u(rng), -10.0 + 100.0 * u(rng))
               : Eigen::Vector2d(u(rng) < 0.5 ? b.min_xy_m.x() - 3.0 * u(rng) : b.max_xy_m.x(),
                                 b.min_xy_m.y() + (b.max_xy_m.y() - b.min_xy_m.y()) * u(rng));
  h.hi = h.lo + Eigen::Vector2d(0.2 + 5.8 * u(rng), 0.2 + 5.8 * u(rng));
  return h;
}

// Rays of every kind the fast column test must not get wrong.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> HardRays(const City& city, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto xy = [&] { return Eigen::Vector2d(-10.0 + 100.0 * u(rng), -10.0 + 100.0 * u(rng)); };
  auto pick = [&](const std::vector<double>& v) { return v[static_cast<std::size_t>(u(rng) * v.size()) % v.size()]; };
  const std::vector<double> eps = {-1e-3, -1e-5, 0.0, 1e-6, 1e-5, 1e-4, 1e-3, 0.02};
  const double res = city.params.resolution_m;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> rays;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d a, b;
    const Eigen::Vector2d p = xy(), q = xy();
    switch (i % 8) {
      case 0:  // anywhere, also under ground and far over the roofs
        a << p, -5.0 + 60.0 * u(rng);
        b << q, -5.0 + 60.0 * u(rng);
        break;
      case 1:  // UAV to a ground receiver
        a << p, 30.0 + 30.0 * u(rng);
        b << q, 0.0;
        break;
      case 2: {  // level, grazing a roof from just above or below
        const double z = pick(city.roofs_m) + pick(eps);
        a << p, z;
        b << q, z;
        break;
      }
      case 3: {  // sloped, ending on a roof level
        a << p, 30.0 + 30.0 * u(rng);
        b << q, pick(city.roofs_m) + pick(eps);
        break;
      }
      case 4: {  // through a voxel corner (x, y on the grid) at a roof level
        const Eigen::Vector2d c(std::round(p.x() / res) * res, std::round(p.y() / res) * res);
        const Eigen::Vector2d d = Eigen::Vector2d(u(rng) - 0.5, u(rng) - 0.5).normalized() * 30.0;
        const double z = pick(city.roofs_m) + pick(eps), dz = u(rng) < 0.5 ? 0.0 : 3.0 * (u(rng) - 0.5);
        a << c - d, z - dz;
        b << c + d, z + dz;
        break;
      }
      case 5:  // vertical, on voxel faces or anywhere
        a << (u(rng) < 0.5 ? Eigen::Vector2d(std::round(p.x()) + pick(eps), std::round(p.y()) + pick(eps)) : p),
            60.0 * u(rng);
        b << a.head<2>(), 60.0 * u(rng);
        break;
      case 6:  // short, from inside a building out or the other way
        a << p, 40.0 * u(rng);
        b = a + Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5) * 8.0;
        if (u(rng) < 0.5) std::swap(a, b);
        break;
      default:  // one end outside the map's range, or a point ray
        a << p, 50.0 * u(rng);
        b << q, 50.0 * u(rng);
        if (u(rng) < 0.3) {
          b.x() = 40000.0 * res;
        } else if (u(rng) < 0.3) {
          b = a;
        }
        break;
    }
    rays.emplace_back(a, b);
  }
  return rays;
}

TEST(EnvironmentTest, FastRayTestsEqualTheOctreeWalkOnHardRays) {
  for (const double res : {1.0, 0.5, 0.7}) {
    City city(res);
    const Environment& env = *city.env;
    const Reference ref{env.tree(), res};
    EnvironmentParams per_metre = city.params;
    per_metre.loss_db_per_m = 0.8;
    const Environment env_per_metre(per_metre, &city.loaded);
    int blocked = 0, n = 0;
    for (const auto& [a, b] : HardRays(city, 4000, 17)) {
      SCOPED_TRACE(testing::Message() << "res " << res << " ray " << n++ << ": " << a.transpose() << " -> "
                                      << b.transpose());
      const bool want = ref.Blocked(a, b);
      blocked += want;
      ASSERT_EQ(env.Blocked(a, b), want);
      ASSERT_EQ(env.OccupiedLength_m(a, b), ref.OccupiedLength_m(a, b));
      ASSERT_EQ(env.LinkPowerFactor(a, b), want ? std::pow(10.0, -2.0) : 1.0);
      ASSERT_EQ(env_per_metre.LinkPowerFactor(a, b), std::pow(10.0, -0.8 * ref.OccupiedLength_m(a, b) / 10.0));
    }
    // Both outcomes are well represented.
    EXPECT_GT(blocked, 800) << res;
    EXPECT_LT(blocked, 3200) << res;
  }
}

// Rays that pass a vertical edge of an occupied voxel within float rounding
// (1e-7 to 1e-5 m), where OctoMap's float ray walk and the exact segment can
// lie on different sides of the edge: the column test's margin is for them.
TEST(EnvironmentTest, RaysGrazingVoxelEdgesEqualTheOctreeWalk) {
  City city(1.0);
  const Environment& env = *city.env;
  const Reference ref{env.tree(), 1.0};
  // (x, y) of a vertical voxel edge on the outside of a building, z in the voxel.
  const octomap::OcTree& tree = env.tree();
  auto occupied = [&](double x, double y, double z) {
    const octomap::OcTreeNode* n = tree.search(x, y, z);
    return n && tree.isNodeOccupied(n);
  };
  std::vector<Eigen::Vector3d> edges;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const double h = it.getSize() / 2.0;
    for (const double sx : {-h, h}) {
      for (const double sy : {-h, h}) {
        const double x = it.getX() + sx, y = it.getY() + sy, z = it.getZ();
        if (occupied(x + 0.5, y + 0.5, z) && occupied(x - 0.5, y + 0.5, z) && occupied(x + 0.5, y - 0.5, z) &&
            occupied(x - 0.5, y - 0.5, z)) {
          continue;
        }
        edges.emplace_back(x, y, z);
      }
    }
  }
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<double> offsets = {0.0, 1e-7, -1e-7, 3e-7, -3e-7, 1e-6, -1e-6, 1e-5, -1e-5};
  int blocked = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d& e = edges[static_cast<std::size_t>(u(rng) * edges.size()) % edges.size()];
    // Along a wall or diagonal past a corner, within a milliradian.
    const double phi = M_PI / 4.0 * std::floor(8.0 * u(rng)) + 1e-3 * (u(rng) - 0.5), length = 10.0 + 40.0 * u(rng);
    const Eigen::Vector3d along(std::cos(phi), std::sin(phi), 0.0), across(-std::sin(phi), std::cos(phi), 0.0);
    const Eigen::Vector3d c = e + across * offsets[i % offsets.size()] + Eigen::Vector3d(0, 0, u(rng) - 0.5);
    const double dz = i % 2 ? 0.0 : 0.1 * (u(rng) - 0.5);
    const Eigen::Vector3d a = c - along * length * (i % 3 ? u(rng) : 0.0) - Eigen::Vector3d(0, 0, dz);
    const Eigen::Vector3d b = c + along * length * u(rng) + Eigen::Vector3d(0, 0, dz);
    SCOPED_TRACE(testing::Message() << "ray " << i << ": " << a.transpose() << " -> " << b.transpose());
    const bool want = ref.Blocked(a, b);
    blocked += want;
    ASSERT_EQ(env.Blocked(a, b), want);
    ASSERT_EQ(env.OccupiedLength_m(a, b), ref.OccupiedLength_m(a, b));
  }
  EXPECT_GT(blocked, 2000) << "of 20000";
  EXPECT_LT(blocked, 19000) << "of 20000";
}

// Where a city's worst eve stands: on the ground at a wall, on a voxel face
// (in float), or on a shadow's edge, the ray from a node 100 - 250 m away
// grazing a building's corner. Blocked decides most of these voxel by voxel
// and walks the rest from near the wall on (Environment::Blocked): both
// must give the octree walk's answer. The ends a float rounding off a face
// are the case where the walk stops in the voxel before the end's key.
TEST(EnvironmentTest, RaysFromAfarToAWallOrAlongAShadowEdgeEqualTheOctreeWalk) {
  for (const double res : {1.0, 0.5}) {
    City city(res);
    const Environment& env = *city.env;
    const Reference ref{env.tree(), res};
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const std::vector<double> offsets = {0.0, 1e-7, -1e-7, 2e-6, -2e-6, 4e-6, -4e-6, 1e-5, -1e-5, 1e-3, -1e-3, 0.3};
    auto pick = [&](const std::vector<double>& v) { return v[static_cast<std::size_t>(u(rng) * v.size()) % v.size()]; };
    // The outer corners of the boxes' footprints and the walls between them.
    const std::vector<Eigen::Vector2d> corners = BoxCorners(city);
    int blocked = 0, n = 0;
    for (int i = 0; i < 12000; ++i) {
      const double phi = 2.0 * M_PI * u(rng), far = 100.0 + 150.0 * u(rng);
      const Eigen::Vector3d a(20.0 + far * std::cos(phi), 30.0 + far * std::sin(phi), 1.0 + 60.0 * u(rng));
      const Eigen::Vector2d c = corners[static_cast<std::size_t>(u(rng) * corners.size()) % corners.size()];
      Eigen::Vector3d b;
      if (i % 2 == 0) {
        // On the shadow edge of corner c: the ground point beyond c on the
        // line from a over it, at the height the ray passes c at.
        const double z_at_c = res * (std::floor(u(rng) * 6.0) + 0.5 + 0.49 * (u(rng) - 0.5));
        if (z_at_c >= a.z()) continue;
        const EdgePoint e = ShadowEdge(a, c, z_at_c);
        b << e.at + e.across * pick(offsets), 0.0;
      } else {
        // On or next to a wall's face, on the ground, off the grid.
        const Eigen::Vector2d w = c + Eigen::Vector2d(u(rng) < 0.5 ? 0.0 : 4.0 * (u(rng) - 0.5),
                                                      u(rng) < 0.5 ? 0.0 : 4.0 * (u(rng) - 0.5));
        b << w.x() + pick(offsets), w.y() + pick(offsets), u(rng) < 0.8 ? 0.0 : pick(offsets) + res;
      }
      SCOPED_TRACE(testing::Message() << "res " << res << " ray " << n++ << ": " << a.transpose() << " -> "
                                      << b.transpose());
      const bool want = ref.Blocked(a, b);
      blocked += want;
      ASSERT_EQ(env.Blocked(a, b), want);
      ASSERT_EQ(env.Blocked(b, a), ref.Blocked(b, a));  // from the wall out
    }
    EXPECT_GT(blocked, n / 10) << res;
    EXPECT_LT(blocked, n - n / 10) << res;
  }
  // The ray a build with the keys of unrounded ends got wrong: b.y rounds to
  // 48.0f, so the end's key is (40, 48, 0), and the walk's last voxel
  // (40, 47, 0), in the second box's corner, is occupied.
  City city(1.0);
  const Reference ref{city.env->tree(), 1.0};
  const Eigen::Vector3d a(-144.01595517083473, 11.953033311749756, 16.838015686303805);
  const Eigen::Vector3d b(40.848354382130097, 47.999999899999999, 0.0);
  EXPECT_TRUE(ref.Blocked(a, b));
  EXPECT_TRUE(city.env->Blocked(a, b));
}

// A fixed-loss link's factor depends on its ends only through their float
// coordinates, which the walk starts from and ends at: the worst-case
// search keeps factors by those floats (WorstCaseSearch::RayMemo). Ends on
// shadow edges, moved within their floats' rounding intervals.
TEST(EnvironmentTest, ALinksFactorDependsOnItsEndsOnlyThroughTheirFloats) {
  City city(1.0);
  const Environment& env = *city.env;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::vector<Eigen::Vector2d> corners = BoxCorners(city);
  // A double with the same float as v: within 0.49 of the float's spacing.
  auto same_float = [&](double v) {
    const float f = static_cast<float>(v);
    const double spacing = std::nextafter(std::abs(f), std::numeric_limits<float>::infinity()) - std::abs(f);
    const double w = static_cast<double>(f) + 0.98 * (u(rng) - 0.5) * spacing;
    EXPECT_EQ(static_cast<float>(w), f);
    return w;
  };
  int blocked = 0, differs = 0;
  for (int i = 0; i < 4000; ++i) {
    const double phi = 2.0 * M_PI * u(rng), far = 60.0 + 150.0 * u(rng);
    const Eigen::Vector3d a(20.0 + far * std::cos(phi), 30.0 + far * std::sin(phi), 30.0 + 40.0 * u(rng));
    const Eigen::Vector2d c = corners[static_cast<std::size_t>(u(rng) * corners.size()) % corners.size()];
    const double z_at_c = std::floor(u(rng) * 6.0) + 0.5 + 0.49 * (u(rng) - 0.5);
    const EdgePoint e = ShadowEdge(a, c, z_at_c);
    const Eigen::Vector3d b(e.at.x() + 1e-5 * (u(rng) - 0.5), e.at.y() + 1e-5 * (u(rng) - 0.5), 0.0);
    const Eigen::Vector3d a2(same_float(a.x()), same_float(a.y()), same_float(a.z()));
    const Eigen::Vector3d b2(same_float(b.x()), same_float(b.y()), 0.0);
    const double f = env.LinkPowerFactor(a, b);
    ASSERT_EQ(env.LinkPowerFactor(a2, b2), f) << a.transpose() << " -> " << b.transpose();
    blocked += f < 1.0;
    // A float's step further across the edge often changes it.
    const Eigen::Vector3d b3(std::nextafter(static_cast<float>(b.x()), 1e9f), b.y(), 0.0);
    differs += env.LinkPowerFactor(a, b3) != f;
  }
  EXPECT_GT(blocked, 400);
  EXPECT_LT(blocked, 3600);
  EXPECT_GT(differs, 0);  // the ends sit on the edges, to a float's step
}

// LinkPowerFactorNear decides all links from a node into a ground square at
// once (the city's difference stencils): wherever it decides, every point of
// the square has that factor by the ray and by the octree walk. Squares from
// a micrometre to a metre across, on shadow edges and at walls, where both
// outcomes are common.
TEST(EnvironmentTest, LinkPowerFactorNearHoldsForEveryLinkIntoItsSquare) {
  for (const double res : {1.0, 0.5}) {
    City city(res);
    const Environment& env = *city.env;
    const Reference ref{env.tree(), res};
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const std::vector<double> radii = {1e-6, 1e-4, 1e-3, 1e-2, 0.1, 0.5};
    const std::vector<Eigen::Vector2d> corners = BoxCorners(city);
    int decided = 0, tests = 0, blocked = 0;
    for (int i = 0; i < 4000; ++i) {
      const double phi = 2.0 * M_PI * u(rng), far = 60.0 + 150.0 * u(rng);
      const Eigen::Vector3d a(20.0 + far * std::cos(phi), 30.0 + far * std::sin(phi), 1.0 + 60.0 * u(rng));
      const Eigen::Vector2d c = corners[static_cast<std::size_t>(u(rng) * corners.size()) % corners.size()];
      const double r = radii[static_cast<std::size_t>(i) % radii.size()];
      Eigen::Vector3d b;
      if (i % 2 == 0) {  // near the shadow edge of corner c
        const double z_at_c = res * (std::floor(u(rng) * 6.0) + 0.5 + 0.49 * (u(rng) - 0.5));
        if (z_at_c >= a.z()) continue;
        const EdgePoint e = ShadowEdge(a, c, z_at_c);
        b << e.at + e.across * (3.0 * r * (u(rng) - 0.5)), 0.0;
      } else if (i % 4 == 1) {  // at or next to a wall (an eve inside a wall's first voxel row too)
        b << c.x() + 4.0 * (u(rng) - 0.5), c.y() + 4.0 * (u(rng) - 0.5), 0.0;
      } else {
        // Inside the wall one voxel thick (x in [60, 61]), often within r of a
        // face: the links to the square's far side cross b's own voxel.
        b << (u(rng) < 0.5 ? 60.0 + 2.0 * r * u(rng) : 61.0 - 2.0 * r * u(rng)), 56.0 + 18.0 * u(rng), 0.0;
      }
      ++tests;
      double factor = -1.0;
      if (!env.LinkPowerFactorNear(a, b, r, factor)) continue;
      ++decided;
      blocked += factor < 1.0;
      for (int k = 0; k < 16; ++k) {
        // The corners, the edges' midpoints, a stencil's points, random ones.
        static const double kOffsets[12][2] = {{-1, -1}, {1, -1}, {-1, 1}, {1, 1}, {0, -1}, {0, 1},
                                               {-1, 0},  {1, 0},  {0, 0},  {1, 1}, {-1, -1}, {0.5, -0.5}};
        const double dx = k < 12 ? kOffsets[k][0] : 2.0 * u(rng) - 1.0, dy = k < 12 ? kOffsets[k][1] : 2.0 * u(rng) - 1.0;
        const Eigen::Vector3d q(b.x() + r * dx, b.y() + r * dy, 0.0);
        SCOPED_TRACE(testing::Message() << "res " << res << " test " << i << " r " << r << ": " << a.transpose()
                                        << " -> " << q.transpose() << " (square around " << b.transpose() << ")");
        ASSERT_EQ(env.LinkPowerFactor(a, q), factor);
        ASSERT_EQ(ref.Blocked(a, q), factor < 1.0);
      }
    }
    EXPECT_GT(decided, tests / 5) << res;
    EXPECT_LT(decided, tests - tests / 10) << res;
    EXPECT_GT(blocked, decided / 10) << res;
    EXPECT_LT(blocked, decided - decided / 10) << res;
  }
}

// HullClear walks only the columns under the hull's ground shadow (the
// apex and the rectangle), row by row. Wherever it says clear, no ray from
// the apex into the rectangle may be blocked; rectangles at walls and
// corners, from apexes near and far, high and low, both outcomes common.
TEST(EnvironmentTest, AClearHullHasNoBlockedRayIntoItsRectangle) {
  for (const double res : {1.0, 0.5}) {
    City city(res);
    const Environment& env = *city.env;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int clear = 0, tests = 0;
    for (int i = 0; i < 3000; ++i) {
      const auto [apex, lo, hi] = RandomHull(city, i, 120.0, rng);
      ++tests;
      if (!env.HullClear(apex, lo, hi)) continue;
      ++clear;
      for (int k = 0; k < 40; ++k) {
        const Eigen::Vector3d q(lo.x() + (hi.x() - lo.x()) * (k < 4 ? k % 2 : u(rng)),
                                lo.y() + (hi.y() - lo.y()) * (k < 4 ? k / 2 : u(rng)), 0.0);
        ASSERT_FALSE(env.Blocked(apex, q)) << "res " << res << " test " << i << ": " << apex.transpose() << " -> "
                                           << q.transpose() << " in [" << lo.transpose() << "], [" << hi.transpose()
                                           << "]";
      }
    }
    EXPECT_GT(clear, tests / 5) << res;
    EXPECT_LT(clear, tests - tests / 5) << res;
  }
}

// NearColumns lists the columns that can come near a ray from an apex into
// a ground rectangle; the ray's voxel test over that list alone must give
// every ray into the rectangle its factor, and so must the widened test of
// a square inside it. Rectangles at walls and corners, from apexes near and
// far, high and low, points on the rectangle's edges and inside, and on the
// shadow edges of the boxes' corners that cross it.
TEST(EnvironmentTest, NearColumnsGiveEveryRayIntoTheirRectangleItsFactor) {
  for (const double res : {1.0, 0.5}) {
    City city(res);
    const Environment& env = *city.env;
    const Reference ref{env.tree(), res};
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const std::vector<Eigen::Vector2d> corners = BoxCorners(city);
    std::vector<std::uint32_t> near;
    int blocked = 0, rays = 0, listed = 0, fat_decided = 0;
    for (int i = 0; i < 1500; ++i) {
      const auto [apex, lo, hi] = RandomHull(city, i, 150.0, rng);
      near.clear();
      ASSERT_TRUE(env.NearColumns(apex, lo, hi, near));
      listed += !near.empty();
      const std::span<const std::uint32_t> list(near);
      std::vector<Eigen::Vector3d> points;
      for (int k = 0; k < 24; ++k) {
        points.emplace_back(lo.x() + (hi.x() - lo.x()) * (k < 4 ? k % 2 : u(rng)),
                            lo.y() + (hi.y() - lo.y()) * (k < 4 ? k / 2 : u(rng)), 0.0);
      }
      for (const Eigen::Vector2d& c : corners) {  // shadow edges through the rectangle
        const double z_at_c = res * (std::floor(u(rng) * 6.0) + 0.5);
        if (z_at_c >= apex.z()) continue;
        const EdgePoint e = ShadowEdge(apex, c, z_at_c);
        for (const double off : {0.0, 1e-6, -1e-6, 1e-3, -1e-3}) {
          const Eigen::Vector2d q = e.at + off * e.across;
          if ((q.array() >= lo.array()).all() && (q.array() <= hi.array()).all()) points.emplace_back(q.x(), q.y(), 0.0);
        }
      }
      for (const Eigen::Vector3d& q : points) {
        SCOPED_TRACE(testing::Message() << "res " << res << " test " << i << ": " << apex.transpose() << " -> "
                                        << q.transpose() << " in [" << lo.transpose() << "], [" << hi.transpose()
                                        << "], " << near.size() << " columns");
        const double want = env.LinkPowerFactor(apex, q);
        ASSERT_EQ(ref.Blocked(apex, q), want < 1.0);
        ASSERT_EQ(env.LinkPowerFactor(apex, q, list), want);
        ++rays;
        blocked += want < 1.0;
        // A small square around q inside the rectangle, decided at once.
        const double r = 0.05 * (hi - lo).minCoeff() * u(rng);
        if (q.x() - r < lo.x() || q.x() + r > hi.x() || q.y() - r < lo.y() || q.y() + r > hi.y()) continue;
        double factor = -1.0;
        if (!env.LinkPowerFactorNear(apex, q, r, factor, &list)) continue;
        ++fat_decided;
        for (const double dx : {-r, 0.0, r}) {
          for (const double dy : {-r, 0.0, r}) ASSERT_EQ(env.LinkPowerFactor(apex, q + Eigen::Vector3d(dx, dy, 0.0)), factor);
        }
      }
    }
    EXPECT_GT(listed, 1500 / 3) << res;
    EXPECT_GT(blocked, rays / 10) << res;
    EXPECT_LT(blocked, rays - rays / 10) << res;
    EXPECT_GT(fat_decided, rays / 4) << res;
  }
}

TEST(EnvironmentTest, FastCollisionTestsEqualTheOctreeLeafLoop) {
  for (const double res : {1.0, 0.5}) {
    City city(res);
    const Environment& env = *city.env;
    const Reference ref{env.tree(), res};
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const std::vector<double> radii = {0.0, 0.3, 1.0, 2.5, 5.0, 7.3};
    int colliding = 0;
    for (int i = 0; i < 3000; ++i) {
      Eigen::Vector3d p(-15.0 + 110.0 * u(rng), -15.0 + 110.0 * u(rng), -5.0 + 60.0 * u(rng));
      if (i % 3 == 0) p.z() = city.roofs_m[i % city.roofs_m.size()] + 6.0 * (u(rng) - 0.5);
      if (i % 50 == 0) p.x() = 40000.0 * res;  // outside the map's range
      const double r = radii[i % radii.size()];
      SCOPED_TRACE(testing::Message() << "res " << res << " point " << p.transpose() << " r " << r);
      const bool want = ref.InCollision(p, r);
      colliding += want;
      ASSERT_EQ(env.InCollision(p, r), want);
    }
    EXPECT_GT(colliding, 150);
    EXPECT_LT(colliding, 2700);
    // Points on the boundary: at the distance the test compares, to the
    // rounding of a double, from the nearest voxel center of a wall.
    const double half_diagonal = res * std::sqrt(3.0) / 2.0;
    for (const double r : radii) {
      for (const double d : {-1e-9, 0.0, 1e-9}) {
        const octomap::point3d c = env.tree().keyToCoord(env.tree().coordToKey(30.0, 20.0, 10.0));  // x = 30.2 wall
        const Eigen::Vector3d p = Eigen::Vector3d(c.x(), c.y(), c.z()) + Eigen::Vector3d(r + half_diagonal + d, 0, 0);
        EXPECT_EQ(env.InCollision(p, r), ref.InCollision(p, r)) << r << " " << d;
      }
    }
    int segments_colliding = 0;
    for (int i = 0; i < 300; ++i) {
      const Eigen::Vector3d a(-10.0 + 100.0 * u(rng), -10.0 + 100.0 * u(rng), 60.0 * u(rng));
      const Eigen::Vector3d b =
          i % 2 ? Eigen::Vector3d(-10.0 + 100.0 * u(rng), -10.0 + 100.0 * u(rng), 60.0 * u(rng))
                : Eigen::Vector3d(a + Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, 0.2 * (u(rng) - 0.5)) * 40.0);
      const double r = radii[i % radii.size()];
      Eigen::Vector3d got = Eigen::Vector3d::Constant(-1.0), want = Eigen::Vector3d::Constant(-2.0);
      const bool hit = ref.SegmentCollision(a, b, r, &want);
      segments_colliding += hit;
      ASSERT_EQ(env.SegmentCollision(a, b, r, &got), hit) << a.transpose() << " -> " << b.transpose() << " r " << r;
      if (hit) {
        EXPECT_EQ(got, want);
      }
    }
    EXPECT_GT(segments_colliding, 50);
    EXPECT_LT(segments_colliding, 250);
  }
}

TEST(EnvironmentTest, APathClearsTheRoofsByTheSafetyRadiusOrHitsTheFirstOneInReach) {
  const City city(1.0);
  const Environment& env = *city.env;
  // Along y = 36 at 50 m, the nearest voxel centers are the 35.4 m box's
  // roof (y >= 40.5, z <= 34.5) and the cylinder's (y <= 25.5, z <= 41.5):
  // farther than 5 m + 0.87 m.
  EXPECT_FALSE(env.SegmentCollision({0, 36, 50}, {90, 36, 50}, 5.0));
  // Along y = 45 at 42 m the box's roof is 7.5 m below, but the loaded 2 m
  // block on it (voxel centers x, y in {44.5, 45.5}, z <= 37.5) comes within
  // 5.87 m where (x - 44.5)^2 + 0.5^2 + 4.5^2 <= 5.87^2, from x = 40.77 on:
  // the first half-metre sample is x = 41.
  Eigen::Vector3d first;
  ASSERT_TRUE(env.SegmentCollision({0, 45, 42}, {90, 45, 42}, 5.0, &first));
  EXPECT_NEAR(first.x(), 41.0, 1e-9);
  EXPECT_DOUBLE_EQ(env.max_top_m(), 42.0);  // the cylinder
}

}  // namespace
}  // namespace uavsec

namespace uavsec {
namespace {

TEST(EnvironmentTest, ASolidThinnerThanAVoxelIsAnErrorNotAHole) {
  EnvironmentParams p;
  p.boxes = {{{60.2, -10.0}, {60.4, 10.0}, 70.0}};  // 0.2 m thick at 1 m voxels: no voxel center inside
  try {
    const Environment env(p);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("environment.boxes[0] contains no voxel center"), std::string::npos)
        << e.what();
  }
  p.resolution_m = 0.1;  // fine enough: two voxels thick
  EXPECT_NO_THROW(Environment{p});
}

TEST(EnvironmentTest, ALoadedLeafFinerThanOurVoxelsMarksTheVoxelItLiesIn) {
  // A 0.1 m leaf at (5.23, 0.77, 3.31) misses every 1 m voxel center but
  // lies in voxel [5, 6] x [0, 1] x [3, 4]: that voxel, and only it, is occupied.
  octomap::OcTree fine(0.1);
  fine.updateNode(octomap::point3d(5.23f, 0.77f, 3.31f), true);
  EnvironmentParams p;
  p.map_file = "scan.bt";
  const Environment env(p, &fine);
  EXPECT_EQ(env.occupied_voxels(), 1);
  EXPECT_TRUE(env.Blocked({0.0, 0.5, 3.5}, {10.0, 0.5, 3.5}));
  EXPECT_FALSE(env.Blocked({0.0, 1.5, 3.5}, {10.0, 1.5, 3.5}));
}

}  // namespace
}  // namespace uavsec
