#pragma once
/// @file
/// The obstacles a UAV flying at a fixed altitude must keep out of, as
/// convex 2-D shapes in the horizontal plane (issue 6): what the trajectory
/// block's keep-out constraints and the detour of the initial path need.
///
/// Shapes are grown by g = safety radius + half a voxel diagonal (the map's
/// collision check treats voxels as their bounding spheres, and a solid's
/// voxels have their centers inside it), so a point outside every shape
/// never collides by Environment::InCollision. A box or cylinder whose top
/// reaches above altitude_m - g becomes its footprint grown by g (a box's
/// rounded-corner offset is approximated by the grown rectangle:
/// conservative). Occupied voxels of a loaded map within the band
/// [altitude - g, altitude + g] that are not the scenario's own solids become
/// one grown square per voxel column. (Many voxels make many squares: a
/// scanned city map plans slowly; boxes and cylinders are the fast way.)

#include <vector>

#include <Eigen/Core>

#include "models/environment.hpp"
#include "models/scenario.hpp"

namespace uavsec {

/// A convex region of the horizontal plane: an axis-aligned rectangle or a disc.
struct KeepOut {
  enum class Kind { kRectangle, kDisc };
  Kind kind{Kind::kRectangle};
  Eigen::Vector2d min_xy_m{Eigen::Vector2d::Zero()};  ///< rectangle
  Eigen::Vector2d max_xy_m{Eigen::Vector2d::Zero()};  ///< rectangle
  Eigen::Vector2d center_xy_m{Eigen::Vector2d::Zero()};  ///< disc
  double radius_m{0.0};                                  ///< disc

  /// Whether p lies strictly inside (the boundary counts as outside).
  bool Contains(const Eigen::Vector2d& p) const;
  /// The point of the shape closest to p (p itself when inside).
  Eigen::Vector2d ClosestPoint(const Eigen::Vector2d& p) const;
  /// Whether the segment a -> b enters the shape's interior.
  bool Intersects(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
};

/// The keep-out shapes for flight at altitude_m with the given safety radius
/// (see the file comment), boxes first, then cylinders, then map voxels.
/// A world computes its own once: World::keep_outs().
std::vector<KeepOut> FlightKeepOuts(const Environment& environment, double altitude_m, double safety_radius_m);

/// A linear keep-out constraint normal . q[waypoint] >= lower (2-D).
struct KeepOutLine {
  int waypoint{0};
  Eigen::Vector2d normal{Eigen::Vector2d::UnitX()};  ///< unit, pointing away from the shape
  double lower{0.0};
};

/// Separating lines for a path (waypoints 0..N, horizontal): for segment n
/// (path[n-1] -> path[n]) and each shape within `reach_m` of it, the closest
/// pair (s, p) gives the line through p (pushed out by margin_m) normal to
/// s - p, with the shape on one side and the whole segment on the other.
/// Requiring both endpoints of the new segment on the segment's side keeps
/// the whole new segment out of the shape (the side is convex): a linear,
/// conservative constraint, one row per endpoint (n - 1 and n, fixed
/// endpoints included: callers drop those). The bound is never tighter than
/// the current point, so the current path stays feasible even where it
/// grazes a grown shape by less than its voxel margin.
std::vector<KeepOutLine> SeparatingLines(const std::vector<KeepOut>& keep_outs,
                                         const std::vector<Eigen::Vector2d>& path, double reach_m,
                                         double margin_m);

}  // namespace uavsec
