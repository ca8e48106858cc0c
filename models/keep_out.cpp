#include "models/keep_out.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <utility>

#include <octomap/OcTree.h>

namespace uavsec {

bool KeepOut::Contains(const Eigen::Vector2d& p) const {
  if (kind == Kind::kDisc) return (p - center_xy_m).squaredNorm() < radius_m * radius_m;
  return (p.array() > min_xy_m.array()).all() && (p.array() < max_xy_m.array()).all();
}

Eigen::Vector2d KeepOut::ClosestPoint(const Eigen::Vector2d& p) const {
  if (kind == Kind::kDisc) {
    const Eigen::Vector2d r = p - center_xy_m;
    const double d = r.norm();
    return d <= radius_m ? p : Eigen::Vector2d(center_xy_m + r * (radius_m / d));
  }
  return p.cwiseMax(min_xy_m).cwiseMin(max_xy_m);
}

bool KeepOut::Intersects(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const Eigen::Vector2d d = b - a;
  if (kind == Kind::kDisc) {
    // Distance from the center to the segment below the radius.
    const double len2 = d.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((center_xy_m - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (a + t * d - center_xy_m).squaredNorm() < radius_m * radius_m;
  }
  // Slab clipping (Liang-Barsky) against the open rectangle.
  double t0 = 0.0, t1 = 1.0;
  for (int i = 0; i < 2; ++i) {
    if (d(i) == 0.0) {
      if (!(a(i) > min_xy_m(i) && a(i) < max_xy_m(i))) return false;
      continue;
    }
    double lo = (min_xy_m(i) - a(i)) / d(i), hi = (max_xy_m(i) - a(i)) / d(i);
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
    if (!(t0 < t1)) return false;
  }
  return true;
}

std::vector<KeepOut> FlightKeepOuts(const Environment& environment, double altitude_m, double safety_radius_m) {
  const EnvironmentParams& p = environment.params();
  // The map marks every voxel whose center lies in a solid, and
  // Environment::InCollision takes a voxel as its bounding sphere: a point
  // farther than radius + half a voxel diagonal from a solid can never
  // collide. Growing by that much makes "outside every shape" imply "no
  // collision" for the map's own check.
  const double grow_m = safety_radius_m + p.resolution_m * std::sqrt(3.0) / 2.0;
  const double floor_m = altitude_m - grow_m;  // what reaches above this is in the way
  std::vector<KeepOut> out;
  for (const BoxObstacle& b : p.boxes) {
    if (!(b.height_m > floor_m)) continue;
    KeepOut k;
    k.kind = KeepOut::Kind::kRectangle;
    k.min_xy_m = b.min_xy_m - Eigen::Vector2d::Constant(grow_m);
    k.max_xy_m = b.max_xy_m + Eigen::Vector2d::Constant(grow_m);
    out.push_back(k);
  }
  for (const CylinderObstacle& c : p.cylinders) {
    if (!(c.height_m > floor_m)) continue;
    KeepOut k;
    k.kind = KeepOut::Kind::kDisc;
    k.center_xy_m = c.center_xy_m;
    k.radius_m = c.radius_m + grow_m;
    out.push_back(k);
  }
  if (!p.map_file.empty() && !environment.empty()) {
    // Occupied voxels of the band [floor, altitude + radius] that no box or
    // cylinder accounts for: one grown square per voxel column. (Voxels of
    // the scenario's own solids are covered by their shapes above; a voxel
    // inside a grown shape adds nothing.)
    const octomap::OcTree& tree = environment.tree();
    const double top_m = altitude_m + grow_m;
    std::set<std::pair<long, long>> columns;
    const double res = p.resolution_m;
    for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
      if (!tree.isNodeOccupied(*it)) continue;
      const double half = it.getSize() / 2.0;
      const octomap::point3d c = it.getCoordinate();
      if (c.z() + half <= floor_m || c.z() - half >= top_m) continue;
      // A coarse leaf spans several columns of the map's resolution.
      for (double x = c.x() - half + res / 2; x < c.x() + half; x += res) {
        for (double y = c.y() - half + res / 2; y < c.y() + half; y += res) {
          // Skipped only when the voxel is one of the scenario's own solids
          // (its center inside the footprint itself): that solid's grown
          // shape then covers the voxel's whole collision reach. A loaded
          // voxel merely inside a grown shape may reach beyond it.
          const Eigen::Vector2d xy(x, y);
          const bool covered =
              std::any_of(p.boxes.begin(), p.boxes.end(),
                          [&](const BoxObstacle& b) {
                            return (xy.array() >= b.min_xy_m.array()).all() && (xy.array() <= b.max_xy_m.array()).all() &&
                                   c.z() - half < b.height_m;
                          }) ||
              std::any_of(p.cylinders.begin(), p.cylinders.end(), [&](const CylinderObstacle& cyl) {
                return (xy - cyl.center_xy_m).norm() <= cyl.radius_m && c.z() - half < cyl.height_m;
              });
          if (!covered) columns.insert({std::lround(std::floor(x / res)), std::lround(std::floor(y / res))});
        }
      }
    }
    for (const auto& [i, j] : columns) {
      KeepOut k;
      k.kind = KeepOut::Kind::kRectangle;
      k.min_xy_m = Eigen::Vector2d(i * res, j * res) - Eigen::Vector2d::Constant(grow_m);
      k.max_xy_m = Eigen::Vector2d((i + 1) * res, (j + 1) * res) + Eigen::Vector2d::Constant(grow_m);
      out.push_back(k);
    }
  }
  return out;
}

namespace {

/// The closest pair of points of segment a -> b and a convex shape: the
/// distance to the shape is convex along the segment, so a golden-section
/// search on its parameter finds it.
std::pair<Eigen::Vector2d, Eigen::Vector2d> ClosestPair(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                                        const KeepOut& shape) {
  const auto at = [&](double t) { return Eigen::Vector2d(a + t * (b - a)); };
  const auto dist = [&](double t) { return (at(t) - shape.ClosestPoint(at(t))).norm(); };
  const double phi = (std::sqrt(5.0) - 1.0) / 2.0;
  double lo = 0.0, hi = 1.0;
  double t1 = hi - phi * (hi - lo), t2 = lo + phi * (hi - lo);
  double f1 = dist(t1), f2 = dist(t2);
  for (int i = 0; i < 60; ++i) {  // (0.618)^60 ~ 3e-13 of the segment
    if (f1 <= f2) {
      hi = t2, t2 = t1, f2 = f1;
      t1 = hi - phi * (hi - lo), f1 = dist(t1);
    } else {
      lo = t1, t1 = t2, f1 = f2;
      t2 = lo + phi * (hi - lo), f2 = dist(t2);
    }
  }
  double t = 0.5 * (lo + hi);
  for (const double end : {0.0, 1.0}) {
    if (dist(end) < dist(t)) t = end;
  }
  return {at(t), shape.ClosestPoint(at(t))};
}

}  // namespace

std::vector<KeepOutLine> SeparatingLines(const std::vector<KeepOut>& keep_outs,
                                         const std::vector<Eigen::Vector2d>& path, double reach_m,
                                         double margin_m) {
  std::vector<KeepOutLine> lines;
  for (std::size_t n = 1; n < path.size(); ++n) {
    const Eigen::Vector2d qa = path[n - 1], qb = path[n];
    for (const KeepOut& shape : keep_outs) {
      const auto [on_segment, on_shape] = ClosestPair(qa, qb, shape);
      const double d = (on_segment - on_shape).norm();
      if (d > reach_m) continue;
      Eigen::Vector2d a = on_segment - on_shape;
      if (d <= 1e-12) {
        // The segment touches the grown shape: push away from its middle.
        const Eigen::Vector2d mid = shape.kind == KeepOut::Kind::kDisc ? shape.center_xy_m
                                                                       : Eigen::Vector2d(0.5 * (shape.min_xy_m + shape.max_xy_m));
        a = 0.5 * (qa + qb) - mid;
        if (a.norm() <= 1e-12) a = Eigen::Vector2d::UnitX();
      }
      a.normalize();
      const double target = a.dot(on_shape) + margin_m;
      for (const std::size_t j : {n - 1, n}) {
        lines.push_back({static_cast<int>(j), a, std::min(target, a.dot(path[j]))});
      }
    }
  }
  return lines;
}

}  // namespace uavsec
