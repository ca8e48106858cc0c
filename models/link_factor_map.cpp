#include "models/link_factor_map.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <octomap/OcTree.h>

namespace uavsec {
namespace {

// Whether the segment a -> b meets the closed box [lo, hi] (slab test).
bool SegmentMeetsBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& lo,
                     const Eigen::Vector3d& hi) {
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double d = b[k] - a[k];
    if (d == 0.0) {
      if (a[k] < lo[k] || a[k] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d, tb = (hi[k] - a[k]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

LinkFactorMap::LinkFactorMap(const Environment& environment, const Eigen::Vector3d& node,
                             const Eigen::Vector2d& center_xy_m, double half_width_m, double cell_m, Near near) {
  Rebuild(environment, node, center_xy_m, half_width_m, cell_m, near);
}

void LinkFactorMap::Rebuild(const Environment& environment, const Eigen::Vector3d& node,
                            const Eigen::Vector2d& center_xy_m, double half_width_m, double cell_m, Near near) {
  if (!node.allFinite() || !center_xy_m.allFinite() || !(node.z() > 0.0) || !(half_width_m > 0.0) ||
      !(cell_m > 0.0) || !std::isfinite(half_width_m) || !std::isfinite(cell_m)) {
    throw std::invalid_argument("LinkFactorMap: needs a finite node above the ground and a positive size and cell (got "
                                "node z " + std::to_string(node.z()) + ", half width " + std::to_string(half_width_m) +
                                " m, cell " + std::to_string(cell_m) + " m)");
  }
  node_ = node;
  cell_tests_ = 0;
  blocked_factor_ = 1.0;
  cores_.clear();
  // The side in cells: the next power of two (so the quadtree splits evenly),
  // capped at 2^kMaxLevels; the cell shrinks to fit (it grows past what was
  // asked only when the cap binds).
  int levels = 0;
  while (levels < kMaxLevels && (1 << levels) * cell_m < 2.0 * half_width_m) ++levels;
  side_ = 1 << levels;
  cell_m_ = 2.0 * half_width_m / side_;
  inv_cell_ = 1.0 / cell_m_;
  x0_m_ = center_xy_m.x() - half_width_m;
  y0_m_ = center_xy_m.y() - half_width_m;
  states_.assign((static_cast<std::size_t>(side_) * side_ + 31) / 32, 0);  // keeps its capacity
  keep_near_ = near;
  near_.clear();
  near_runs_.assign(near != Near::kNone ? static_cast<std::size_t>(side_) * side_ : 0, {0, 0});

  // Blocked proofs need a fixed loss per blocked link (a per-metre loss
  // needs each ray's length inside the buildings) and the scenario's solids.
  const EnvironmentParams& p = environment.params();
  // And a ray with an end outside the octree's key range counts as free
  // (Environment::Blocked): proofs of blockage only where both ends are in
  // it (the raster is a box, so its corners decide).
  auto in_range = [&](double x, double y, double z) {
    octomap::OcTreeKey key;
    return environment.tree().coordToKeyChecked(octomap::point3d(static_cast<float>(x), static_cast<float>(y),
                                                                 static_cast<float>(z)),
                                                key);
  };
  const double x_end = x0_m_ + 2.0 * half_width_m, y_end = y0_m_ + 2.0 * half_width_m;
  const bool keys = !environment.empty() && in_range(node.x(), node.y(), node.z()) && in_range(x0_m_, y0_m_, 0.0) &&
                    in_range(x_end, y0_m_, 0.0) && in_range(x0_m_, y_end, 0.0) && in_range(x_end, y_end, 0.0);
  if (keys && p.loss_db_per_m == 0.0) {
    blocked_factor_ = std::pow(10.0, -p.blocked_loss_db / 10.0);  // Environment::LinkPowerFactor's
    const double res = p.resolution_m;
    // The walk runs in float from float ends: its error grows with the
    // coordinates' size (half an ulp is 8 mm at 131 km), so the margin does too.
    const double size = std::max({node.cwiseAbs().maxCoeff(), std::abs(x0_m_), std::abs(y0_m_), std::abs(x_end),
                                  std::abs(y_end)});
    const double margin = kMargin_m + 1e-5 * size;
    const double shrink = 0.5 * res + margin;
    const double z_lo = res + margin, z_cap = node.z() - margin;
    auto add = [&](double x0, double y0, double x1, double y1, double height_m) {
      const Core c{{x0 + shrink, y0 + shrink, z_lo}, {x1 - shrink, y1 - shrink, std::min(height_m - shrink, z_cap)}};
      if (c.lo.x() < c.hi.x() && c.lo.y() < c.hi.y() && c.lo.z() < c.hi.z()) cores_.push_back(c);
    };
    for (const auto& b : p.boxes) add(b.min_xy_m.x(), b.min_xy_m.y(), b.max_xy_m.x(), b.max_xy_m.y(), b.height_m);
    for (const auto& c : p.cylinders) {
      // The square inscribed in the circle.
      const double h = c.radius_m / std::numbers::sqrt2;
      add(c.center_xy_m.x() - h, c.center_xy_m.y() - h, c.center_xy_m.x() + h, c.center_xy_m.y() + h, c.height_m);
    }
  }
  Build(environment, 0, 0, side_);
}

bool LinkFactorMap::Shadowed(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const {
  const Eigen::Vector3d corners[4] = {{lo.x(), lo.y(), 0.0}, {hi.x(), lo.y(), 0.0}, {lo.x(), hi.y(), 0.0},
                                      {hi.x(), hi.y(), 0.0}};
  for (const Core& c : cores_) {
    if (std::all_of(std::begin(corners), std::end(corners),
                    [&](const Eigen::Vector3d& q) { return SegmentMeetsBox(node_, q, c.lo, c.hi); })) {
      return true;
    }
  }
  return false;
}

void LinkFactorMap::Fill(int i0, int j0, int size, unsigned state) {
  for (int i = i0; i < i0 + size; ++i) {
    for (int j = j0; j < j0 + size; ++j) {
      const std::size_t k = static_cast<std::size_t>(i) * side_ + j;
      states_[k >> 5] |= static_cast<std::uint64_t>(state) << (2 * (k & 31));
    }
  }
}

void LinkFactorMap::Build(const Environment& env, int i0, int j0, int size) {
  ++cell_tests_;
  Eigen::Vector2d lo, hi;
  CellRectangle(i0, j0, size, lo, hi);
  // (A cell in a core's shadow is never clear, since the cores lie in
  // occupied voxels: the cheap test first gives the same states.)
  if (Shadowed(lo, hi)) return Fill(i0, j0, size, kBlocked);
  if (env.HullClear(node_, lo, hi)) return Fill(i0, j0, size, kClear);
  if (size == 1) {  // unknown: its points take the ray, over its near columns if kept
    if (keep_near_ == Near::kLazy) {
      near_runs_[static_cast<std::size_t>(i0) * side_ + j0] = {kNotYet, 0};
    } else if (keep_near_ == Near::kEager) {
      const auto begin = static_cast<std::uint32_t>(near_.size());
      if (env.NearColumns(node_, lo, hi, near_)) {
        near_runs_[static_cast<std::size_t>(i0) * side_ + j0] = {begin, static_cast<std::uint32_t>(near_.size())};
      }
    }
    return;
  }
  const int h = size / 2;
  Build(env, i0, j0, h);
  Build(env, i0 + h, j0, h);
  Build(env, i0, j0 + h, h);
  Build(env, i0 + h, j0 + h, h);
}

bool LinkFactorMap::NearColumnsOf(const Environment& environment, double x_m, double y_m, double radius_m,
                                  std::span<const std::uint32_t>& near) const {
  if (near_runs_.empty()) return false;
  // The cells of the square's corners, as Lookup finds a point's: a point
  // between them in x and in y lies in the same cell (the index is monotone).
  std::size_t lo = 0, hi = 0;
  if (!CellOf(x_m - radius_m, y_m - radius_m, lo) || !CellOf(x_m + radius_m, y_m + radius_m, hi) || lo != hi) {
    return false;
  }
  if (near_runs_[lo].first == kNotYet) {
    // The cell Build left undecided, with the rectangle it tested.
    Eigen::Vector2d c_lo, c_hi;
    CellRectangle(static_cast<int>(lo / side_), static_cast<int>(lo % side_), 1, c_lo, c_hi);
    const auto begin = static_cast<std::uint32_t>(near_.size());
    near_runs_[lo] = {0, 0};
    if (environment.NearColumns(node_, c_lo, c_hi, near_)) {
      near_runs_[lo] = {begin, static_cast<std::uint32_t>(near_.size())};
    }
  }
  const auto [begin, end] = near_runs_[lo];
  if (begin == end) return false;  // a decided cell, or none kept
  near = std::span<const std::uint32_t>(near_.data() + begin, end - begin);
  return true;
}

bool LinkFactorMap::Serves(const LinkFactorMap* links, const Eigen::Vector3d& node) {
  if (links == nullptr || links->side_ == 0) return false;
  if (links->node_ != node) throw std::logic_error("LinkFactorMap: a map from another node");
  return true;
}

double LinkFactorMap::Fraction(unsigned state) const {
  if (side_ == 0) return 0.0;
  long n = 0;
  const std::size_t cells = static_cast<std::size_t>(side_) * side_;
  for (std::size_t k = 0; k < cells; ++k) n += ((states_[k >> 5] >> (2 * (k & 31))) & 3u) == state;
  return static_cast<double>(n) / static_cast<double>(cells);
}

}  // namespace uavsec
