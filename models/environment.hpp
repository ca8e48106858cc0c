#pragma once
/// @file
/// The city the mission flies over (issue 6): buildings as boxes and
/// cylinders standing on the ground (z = 0), and/or a loaded OctoMap, built
/// into one octomap::OcTree. It answers the two questions the radio and
/// flight models ask: is the straight path between two points blocked (line
/// of sight, by walking the octree's voxels along the ray), and is a point
/// within a safety radius of an obstacle (collision).
///
/// Loading and writing map files is I/O and lives in sim/map_io.hpp; this
/// model takes an already loaded tree.
///
/// Thread safety: after construction every method is const and only reads
/// the tree (OctoMap's search and key computations do not modify it), so
/// concurrent calls are safe.

#include <memory>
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
  std::string map_file;  ///< an OctoMap (.bt or .ot) merged in; read by sim/map_io.hpp
  /// Extra path loss of a blocked link [dB] (the default model), ...
  double blocked_loss_db{20.0};
  /// ... or, when > 0, a loss per metre of occupied space the ray crosses [dB/m].
  double loss_db_per_m{0.0};

  /// True when there is nothing to build (then every link is line of sight).
  bool empty() const { return boxes.empty() && cylinders.empty() && map_file.empty(); }
  /// Records every broken rule in `c`: resolution > 0, boxes with min < max
  /// and height > 0, cylinders with radius and height > 0, losses >= 0.
  void Check(const FieldChecker& c) const;
  void Validate() const;
};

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

  /// Whether any occupied voxel comes within radius_m of p (voxels taken as
  /// their bounding spheres: conservative by at most half a voxel diagonal).
  bool InCollision(const Eigen::Vector3d& p, double radius_m) const;
  /// The first point (from a) of the segment a -> b, sampled every half
  /// voxel, that is InCollision; false if none.
  bool SegmentCollision(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m,
                        Eigen::Vector3d* first = nullptr) const;

 private:
  EnvironmentParams params_;
  std::unique_ptr<octomap::OcTree> tree_;
  long occupied_voxels_{0};
};

}  // namespace uavsec
