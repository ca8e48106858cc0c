#pragma once
/// @file
/// The city the mission flies over (issue 6): buildings as boxes and
/// cylinders standing on the ground (z = 0), and/or a loaded OctoMap, built
/// into one octomap::OcTree. It answers the two questions the radio and
/// flight models ask: is the straight path between two points blocked (line
/// of sight, by walking the octree's voxels along the ray), and is a point
/// within a safety radius of an obstacle (collision).
///
/// Loading and writing map files is I/O and lives in sim/io/map_io.hpp; this
/// model takes an already loaded tree.
///
/// Speed: the worst-case search and Monte Carlo cast millions of rays, most
/// of which pass above every roof. At construction the model keeps, per
/// voxel column, the lowest and highest occupied voxel (and the same per
/// 8 x 8-column tile); a ray or a collision query first walks these columns
/// (a 2-D Amanatides-Woo walk with a margin of about 1e-5 of the coordinates'
/// size, far above OctoMap's float rounding) and only when the column test
/// cannot rule out an occupied voxel does it walk the octree: OctoMap's ray
/// walk (computeRayKeys, replayed key by key so that Blocked stops at the
/// first occupied voxel) or the voxels near the point, each looked up in one
/// bit per voxel of the occupied bounding box instead of the octree. The
/// column test is conservative, so every answer is exactly the one of the
/// plain octree walk (tests/models/environment_test.cpp compares the two).
/// A ray the column test cannot rule out is next decided voxel by voxel:
/// clear when no occupied voxel but the end's comes within the margin of
/// the segment, blocked when it passes through an occupied one (not at the
/// end) deeper than the margin, where the walk's rounding cannot change
/// which voxels it visits. Only the rest (a ray grazing a corner within the
/// margin: a shadow's edge, where a city's worst eve stands) take OctoMap's
/// walk, and only from where the segment first comes near an occupied voxel
/// or the end: the walk's state there is replayed exactly, axis by axis.
/// Memory: 4 bytes per column and a bit per voxel of the occupied bounding
/// box (a 400 m x 300 m x 70 m city at 1 m: 0.5 MB + 1 MB); maps whose box
/// would need more than 16 MB of columns get coarser columns, over 32 MB of
/// bits the octree is searched instead.
///
/// Thread safety: after construction every method is const and only reads
/// the tree and the column map (OctoMap's search and key computations do not
/// modify it), so concurrent calls are safe.

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "models/validation.hpp"

namespace octomap {
class OcTree;
}

namespace uavsec {

/// A building with a rectangular footprint, axis aligned, from the ground
/// up to height_m.
struct BoxObstacle {
  Eigen::Vector2d min_xy_m{Eigen::Vector2d::Zero()};
  Eigen::Vector2d max_xy_m{Eigen::Vector2d::Zero()};
  double height_m{0.0};
};

/// A round building (or tower, tree) from the ground up to height_m.
struct CylinderObstacle {
  Eigen::Vector2d center_xy_m{Eigen::Vector2d::Zero()};
  double radius_m{0.0};
  double height_m{0.0};
};

struct EnvironmentParams {
  double resolution_m{1.0};  ///< voxel edge of the built map
  std::vector<BoxObstacle> boxes;
  std::vector<CylinderObstacle> cylinders;
  std::string map_file;  ///< an OctoMap (.bt or .ot) merged in; read by sim/io/map_io.hpp
  /// Extra path loss of a blocked link [dB] (the default model), ...
  double blocked_loss_db{20.0};
  /// ... or, when > 0, a loss per metre of occupied space the ray crosses [dB/m].
  double loss_db_per_m{0.0};
  /// Clearance the UAV keeps from every obstacle [m]: planned and flown
  /// paths closer than this count as colliding.
  double safety_radius_m{5.0};

  /// True when there is nothing to build (then every link is line of sight).
  bool empty() const { return boxes.empty() && cylinders.empty() && map_file.empty(); }
  /// Records every broken rule in `c`: resolution > 0, boxes with min < max
  /// and height > 0, cylinders with radius and height > 0, losses >= 0.
  void Check(const FieldChecker& c) const;
  void Validate() const;
  /// Every field equal (the obstacles exactly): the same map is built.
  bool operator==(const EnvironmentParams& other) const;
  /// How many voxels the boxes and cylinders fill at resolution_m, from
  /// above (each solid's bounding box in voxel centers; overlaps counted
  /// twice), before anything is built: the map's size and time grow with it
  /// (kMapBytesPerVoxel, about a microsecond per voxel to build).
  double EstimatedVoxels() const;
};

/// OctoMap's memory per voxel of a built map (leaf and inner nodes, before
/// pruning), measured on urban.yaml at 1, 0.5 and 0.25 m (1e5 - 6.5e6
/// voxels: 50 - 52 bytes each), rounded up.
inline constexpr double kMapBytesPerVoxel = 56.0;

class Environment {
 public:
  /// Builds the map: every voxel whose center lies in a box or cylinder is
  /// occupied; the occupied voxels of `loaded` (if given, any resolution)
  /// are added. @throws std::invalid_argument on invalid params.
  explicit Environment(const EnvironmentParams& params, const octomap::OcTree* loaded = nullptr);
  ~Environment();
  Environment(const Environment&) = delete;
  Environment& operator=(const Environment&) = delete;

  bool empty() const { return occupied_voxels_ == 0; }
  long occupied_voxels() const { return occupied_voxels_; }
  const EnvironmentParams& params() const { return params_; }
  const octomap::OcTree& tree() const { return *tree_; }
  /// Top of the highest occupied voxel [m]; -infinity when empty(). A point
  /// above max_top_m() + radius + half a voxel diagonal is never InCollision.
  double max_top_m() const;

  /// Whether an occupied voxel lies on the segment a -> b (the voxel of b
  /// itself excluded, so a receiver standing next to a wall is not blocked
  /// by it). Points outside the map's range count as free.
  bool Blocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  /// Length of the segment inside occupied voxels [m]: the share of the
  /// traversed voxels that are occupied times |b - a|.
  double OccupiedLength_m(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  /// The power factor of the link a -> b: 1 in line of sight; else
  /// 10^(-loss/10) with the fixed loss, or the per-metre loss times
  /// OccupiedLength_m when loss_db_per_m > 0.
  double LinkPowerFactor(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  /// LinkPowerFactor(a, b') of every b' = b + (dx, dy, 0) with |dx|, |dy| <=
  /// radius_m at once, when one value holds for all of them and the voxels
  /// near the segments prove it (then true, and `factor` is that value,
  /// exactly LinkPowerFactor's); false when undecided (each b' its own ray).
  /// The fixed-loss model only (false with loss_db_per_m > 0). For the
  /// six-point stencils of the worst-case search in a city.
  /// `near`, optional: NearColumns(a, lo, hi) of a rectangle holding the
  /// whole square, as in LinkPowerFactor below.
  bool LinkPowerFactorNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m, double& factor,
                           const std::span<const std::uint32_t>* near = nullptr) const;
  /// The occupied voxel columns that can come near a ray from `apex` (z > 0)
  /// to any point of the ground rectangle [lo_xy, hi_xy] (those meeting the
  /// hull of the two widened by twice the ray walk's margin), appended to
  /// `out` as indices for `near` below; false, and nothing appended, where a
  /// list cannot help (an empty map, columns coarser than a voxel, no voxel
  /// bits) or the apex is not above the ground.
  bool NearColumns(const Eigen::Vector3d& apex, const Eigen::Vector2d& lo_xy, const Eigen::Vector2d& hi_xy,
                   std::vector<std::uint32_t>& out) const;
  /// LinkPowerFactor(a, b) exactly, with the ray's voxel test over the
  /// columns `near` instead of those along the ray (a long ray over a city
  /// meets many empty tiles). `near` must be NearColumns(a, lo, hi) of a
  /// rectangle that holds (b.x, b.y), with b.z = 0: the caller's promise (a
  /// list for another rectangle gives wrong factors). For the link factor
  /// maps' undecided cells (models/link_factor_map.hpp).
  double LinkPowerFactor(const Eigen::Vector3d& a, const Eigen::Vector3d& b, std::span<const std::uint32_t> near) const;
  /// True only if no occupied voxel (widened by the ray walk's rounding
  /// margin) meets the convex hull of `apex` (z > 0) and the ground
  /// rectangle [lo_xy, hi_xy] x {0}: then every link from `apex` to a point
  /// of the rectangle is in line of sight, LinkPowerFactor exactly 1. False
  /// means "maybe blocked" (conservative). For certified bounds over a cell
  /// of the eve's disk (models/worst_case_certificate.hpp).
  bool HullClear(const Eigen::Vector3d& apex, const Eigen::Vector2d& lo_xy, const Eigen::Vector2d& hi_xy) const;
  /// The smallest LinkPowerFactor any link of length <= length_m can have.
  double MinLinkPowerFactor(double length_m) const;

  /// Whether any occupied voxel comes within radius_m of p (voxels taken as
  /// their bounding spheres: conservative by at most half a voxel diagonal).
  /// A point whose neighbourhood leaves the map's range counts as free.
  bool InCollision(const Eigen::Vector3d& p, double radius_m) const;
  /// The first point (from a) of the segment a -> b, sampled every half
  /// voxel, that is InCollision; false if none.
  bool SegmentCollision(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m,
                        Eigen::Vector3d* first = nullptr) const;

 private:
  struct Columns;  // the per-column occupied z ranges of the fast tests
  // Blocked, with the voxel test over `near` (NearColumns) when given.
  bool BlockedNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                   const std::span<const std::uint32_t>* near) const;

  EnvironmentParams params_;
  std::unique_ptr<octomap::OcTree> tree_;
  long occupied_voxels_{0};
  std::unique_ptr<const Columns> columns_;  // null when empty()
  double blocked_factor_{1.0};              // 10^(-blocked_loss_db / 10), once
};

}  // namespace uavsec
