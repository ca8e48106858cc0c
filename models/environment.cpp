// Over 500 lines: one implementation of the map, whose octree, 2.5-D column
// index (Environment::Columns) and ray, hull and collision queries share the
// index's private layout; split, that layout would have to move into a header.
#include "models/environment.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <octomap/OcTree.h>

namespace uavsec {
namespace {

// The float point OctoMap's walk and keys use. Out of line: g++ 12.2 at
// -O2/-O3, inlining it into a caller that reads the coordinates back as
// double (Pd below; OctoMap's coordToKey), compiled the round trip
// double -> float -> double of x and y into a plain copy of the doubles
// (seen here: Pd(a).x() == a.x() for a.x() = -144.01595517083473; a key of
// y = 47.9999999 taken as that of 47.9999999 instead of 48.0f). A call
// returns the float values themselves.
[[gnu::noinline]] octomap::point3d P(const Eigen::Vector3d& v) {
  return octomap::point3d(static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z()));
}

// The point OctoMap's ray walk really starts from: P(v), back in double.
Eigen::Vector3d Pd(const Eigen::Vector3d& v) {
  const octomap::point3d f = P(v);
  return {f.x(), f.y(), f.z()};
}

// The keys [bottom, top] of the occupied voxels of a column (or a tile of
// columns); empty when bottom > top.
struct Span {
  std::uint16_t bottom{0xFFFF}, top{0};
  bool empty() const { return bottom > top; }
  void Add(int lo, int hi) {
    bottom = static_cast<std::uint16_t>(std::min<int>(bottom, lo));
    top = static_cast<std::uint16_t>(std::max<int>(top, hi));
  }
  bool Overlaps(int lo, int hi) const { return lo <= top && hi >= bottom && !empty(); }
};

// floor(v) for v in int's range, without the libm call of std::floor on
// plain x86-64.
int FloorToInt(double v) {
  const int i = static_cast<int>(v);
  return i - (static_cast<double>(i) > v);
}

// The segment o + t d, t in [0, 1], with the reciprocals of d (0 where d
// is 0) that spare the walks below their divisions.
struct Line {
  Eigen::Vector3d o, d, inv;
  Line(const Eigen::Vector3d& from, const Eigen::Vector3d& to) : o(from), d(to - from) {
    for (int i = 0; i < 3; ++i) inv[i] = std::abs(d[i]) < 1e-300 ? 0.0 : 1.0 / d[i];
  }
  double At(int axis, double t) const { return o[axis] + t * d[axis]; }
  // Narrows [u0, u1] to the t at which coordinate `axis` lies in [lo, hi];
  // false when no t is left.
  bool Clip(int axis, double lo, double hi, double& u0, double& u1) const {
    if (inv[axis] == 0.0) return o[axis] >= lo && o[axis] <= hi && u0 <= u1;
    double t0 = (lo - o[axis]) * inv[axis], t1 = (hi - o[axis]) * inv[axis];
    if (t0 > t1) std::swap(t0, t1);
    u0 = std::max(u0, t0);
    u1 = std::min(u1, t1);
    return u0 <= u1;
  }
};

// The 2-D cells (i, j) in [i_lo, i_hi] x [j_lo, j_hi] of the grid with
// corner (x0, y0) and edge cell_m that the part t in [u0, u1] of the line
// comes within `margin` of (in x and in y: a superset of every cell a tube
// of that radius touches). Calls f(i, j, v0, v1) with the part [v0, v1] of
// the line over the cell and its margin, and stops at the first true.
// A slab walk (column by column in x, then the cells of that column in y):
// it visits what Amanatides-Woo does plus the cells within the margin.
template <typename F>
bool Walk(const Line& l, double u0, double u1, double margin, double x0, double y0, double cell_m, int i_lo,
          int i_hi, int j_lo, int j_hi, F&& f) {
  const double per_cell = 1.0 / cell_m;
  auto index = [&](double v, double v0, int lo, int hi) {
    return FloorToInt(std::clamp((v - v0) * per_cell, double(lo), double(hi)));
  };
  const double xa = l.At(0, u0), xb = l.At(0, u1);
  const int i_first = index(std::min(xa, xb) - margin, x0, i_lo, i_hi);
  const int i_last = index(std::max(xa, xb) + margin, x0, i_lo, i_hi);
  for (int i = i_first; i <= i_last; ++i) {
    double v0 = u0, v1 = u1;
    if (!l.Clip(0, x0 + i * cell_m - margin, x0 + (i + 1) * cell_m + margin, v0, v1)) continue;
    const double ya = l.At(1, v0), yb = l.At(1, v1);
    const int j_first = index(std::min(ya, yb) - margin, y0, j_lo, j_hi);
    const int j_last = index(std::max(ya, yb) + margin, y0, j_lo, j_hi);
    for (int j = j_first; j <= j_last; ++j) {
      double w0 = v0, w1 = v1;
      if (!l.Clip(1, y0 + j * cell_m - margin, y0 + (j + 1) * cell_m + margin, w0, w1)) continue;
      if (f(i, j, w0, w1)) return true;
    }
  }
  return false;
}

// OctoMap's computeRayKeys (OcTreeBaseImpl.hxx, 1.9), statement for
// statement so that it visits the same keys, in the same order, but hands
// each to `visit` instead of storing it, and stops when visit returns true.
// False when an end lies outside the map's range.
//
// skip_to_m > 0 leaves out the visits of the walk's first skip_to_m metres
// (the caller knows them to be free, and that the walk does not end there);
// the walk stops (true, as at its end) before a voxel it enters past
// stop_after_m (the caller knows every voxel from there on to be free).
// Each axis' face crossings t_max are a sequence of its own (t_max +=
// t_delta), and the walk takes them in increasing order, so after all those
// below skip_to_m the walk's state is each axis' count of them: replayed
// axis by axis, with the same additions, it is the walk's to the bit.
template <typename F>
bool WalkRayKeys(const octomap::OcTree& tree, const octomap::point3d& origin, const octomap::point3d& end, F&& visit,
                 double skip_to_m = 0.0, double stop_after_m = std::numeric_limits<double>::infinity()) {
  octomap::OcTreeKey key_origin, key_end;
  if (!tree.coordToKeyChecked(origin, key_origin) || !tree.coordToKeyChecked(end, key_end)) return false;
  if (key_origin == key_end) return true;  // same tree cell, we're done
  if (!(skip_to_m > 0.0) && visit(key_origin)) return true;
  octomap::point3d direction = (end - origin);
  float length = (float)direction.norm();
  direction /= length;
  int step[3];
  double t_max[3];
  double t_delta[3];
  octomap::OcTreeKey current_key = key_origin;
  for (unsigned int i = 0; i < 3; ++i) {
    if (direction(i) > 0.0) {
      step[i] = 1;
    } else if (direction(i) < 0.0) {
      step[i] = -1;
    } else {
      step[i] = 0;
    }
    if (step[i] != 0) {
      double voxel_border = tree.keyToCoord(current_key[i]);
      voxel_border += (float)(step[i] * tree.getResolution() * 0.5);
      t_max[i] = (voxel_border - origin(i)) / direction(i);
      t_delta[i] = tree.getResolution() / std::fabs(direction(i));
    } else {
      t_max[i] = std::numeric_limits<double>::max();
      t_delta[i] = std::numeric_limits<double>::max();
    }
  }
  if (skip_to_m > 0.0) {
    for (unsigned int i = 0; i < 3; ++i) {
      while (t_max[i] < skip_to_m) {
        current_key[i] = static_cast<octomap::key_type>(current_key[i] + step[i]);
        t_max[i] += t_delta[i];
      }
    }
  }
  while (true) {
    unsigned int dim;
    if (t_max[0] < t_max[1]) {
      dim = t_max[0] < t_max[2] ? 0 : 2;
    } else {
      dim = t_max[1] < t_max[2] ? 1 : 2;
    }
    current_key[dim] = static_cast<octomap::key_type>(current_key[dim] + step[dim]);
    const double entry = t_max[dim];  // where the walk enters current_key
    t_max[dim] += t_delta[dim];
    if (current_key == key_end) break;
    if (entry > stop_after_m) break;
    // Past the end by accumulated rounding: OctoMap stops here too.
    const double dist_from_origin = std::min(std::min(t_max[0], t_max[1]), t_max[2]);
    if (dist_from_origin > length) break;
    if (visit(current_key)) break;
  }
  return true;
}

}  // namespace

// Per voxel column of the occupied bounding box: the keys of its lowest and
// highest occupied voxel; per tile of kTile x kTile columns the same. Every
// occupied voxel lies inside its column's span, so a query that stays
// outside the spans of all columns it comes near cannot meet one. Very
// large loaded maps get coarser columns (2^shift voxels wide) so that the
// map stays below kMaxCells columns. Besides, one bit per voxel of the box
// (when it has at most kMaxBits voxels) answers "occupied?" without the
// descent of the octree.
struct Environment::Columns {
  static constexpr int kTile = 8;
  static constexpr long kMaxCells = 1L << 22;  // 16 MB of spans
  static constexpr long kMaxBits = 1L << 28;   // 32 MB of bits

  double res_m{1.0};
  int key_offset{0};   // the key of the voxel [0, res_m)
  int shift{0};        // a column is 2^shift voxels wide
  int kx0{0}, ky0{0};  // the key of the first column's first voxel
  int nx{0}, ny{0}, tnx{0}, tny{0};
  std::vector<Span> cells, tiles;  // x fastest
  int min_key[3]{}, max_key[3]{};  // the occupied voxels' bounding box
  bool all_finest{true};           // every occupied leaf is one voxel (no pruned leaves)
  std::vector<std::uint64_t> bits;  // x fastest, then y, then z; empty over kMaxBits
  long stride_y{0}, stride_z{0};

  explicit Columns(const octomap::OcTree& tree);

  double Edge_m(int key) const { return (key - key_offset) * res_m; }  // lower face of voxel `key`
  double cell_m() const { return res_m * static_cast<double>(1 << shift); }
  const Span* CellAt(int kx, int ky) const {
    if (kx < kx0 || ky < ky0) return nullptr;
    const int cx = (kx - kx0) >> shift, cy = (ky - ky0) >> shift;
    if (cx >= nx || cy >= ny) return nullptr;
    return &cells[static_cast<std::size_t>(cy) * nx + cx];
  }
  // Exactly tree.search(k) && tree.isNodeOccupied(...): the bits, or the
  // search where the column's span does not rule the voxel out.
  bool Occupied(const octomap::OcTree& tree, const octomap::OcTreeKey& k) const {
    const Span* s = CellAt(k[0], k[1]);
    if (!s || !s->Overlaps(k[2], k[2])) return false;
    if (!bits.empty()) {
      if (k[0] > max_key[0] || k[1] > max_key[1]) return false;
      const long i = (k[2] - min_key[2]) * stride_z + (k[1] - min_key[1]) * stride_y + (k[0] - min_key[0]);
      return (bits[static_cast<std::size_t>(i >> 6)] >> (i & 63)) & 1U;
    }
    const octomap::OcTreeNode* n = tree.search(k);
    return n && tree.isNodeOccupied(n);
  }
  // Whether a point with z in [za, zb] widened by margin lies in the span.
  bool ZOverlaps(const Span& s, double za, double zb, double margin) const {
    return !s.empty() && std::min(za, zb) - margin <= Edge_m(s.top + 1) &&
           std::max(za, zb) + margin >= Edge_m(s.bottom);
  }

  // False only when OctoMap's ray walk from P(a) to P(b) meets no occupied voxel.
  bool RayMayHit(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;
  // What OctoMap's ray walk from P(a) to P(b) finds (Blocked), decided
  // voxel by voxel where the walk's rounding cannot matter: kClear when no
  // occupied voxel but the end's comes within the margin of the segment,
  // kBlocked when the segment passes through an occupied one (not the
  // end's) deeper than the margin, else kUnknown, with skip_to_m: how far
  // from P(a) the walk visits only free voxels and cannot end, and
  // stop_after_m: from where on it visits only free voxels. With
  // radius_m > 0 a kClear or kBlocked holds for the walks from P(a) to
  // every b' = b + (dx, dy, 0), |dx|, |dy| <= radius_m: each of their
  // segments lies within radius_m * sqrt(2) of this one, so the margin
  // grows by that, and an occupied voxel at the end is passed over only
  // when it is every b''s end voxel (kUnknown carries no skip or stop then).
  enum class RayVerdict { kClear, kBlocked, kUnknown };
  struct RayVoxelsResult {
    RayVerdict verdict{RayVerdict::kUnknown};
    double skip_to_m{0.0};
    double stop_after_m{std::numeric_limits<double>::infinity()};
  };
  // `near`: the columns that can come near every segment the verdict is
  // for (NearColumns), instead of those along the ray.
  RayVoxelsResult RayVoxels(const octomap::OcTree& tree, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            double radius_m = 0.0, const std::span<const std::uint32_t>* near = nullptr) const;
  // Exactly the test of InCollision's leaf loop over the key box [lo, hi]
  // when all_finest (as the tree is built: lazily, never pruned); else true.
  bool NearOccupied(const octomap::OcTree& tree, const Eigen::Vector3d& p, double radius_m,
                    const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi) const;
  // False only when no column box (widened by margin) meets the hull of
  // apex and the ground rectangle [lo, hi].
  bool HullMayHit(const Eigen::Vector3d& apex, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const;
  double HullMargin_m(const Eigen::Vector3d& apex, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const;
  // One occupied column's box (its span's bottom to top).
  struct ColumnBox {
    double x0, x1, y0, y1, z0, z1;
  };
  // Calls on_column(box, j * nx + i) for each column box that meets the hull widened by
  // margin (stops at the first true; returns whether it stopped).
  template <typename F>
  bool VisitHullColumns(const Eigen::Vector3d& apex, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                        double margin, F&& on_column) const;

  // Sorted disjoint t-intervals of a -> b outside which no point of the
  // segment comes within reach_m of an occupied voxel.
  std::vector<std::pair<double, double>> HotIntervals(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                                      double reach_m) const;
};

void EnvironmentParams::Check(const FieldChecker& c) const {
  c.Positive("resolution_m", resolution_m);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const BoxObstacle& b = boxes[i];
    const std::string f = "boxes[" + std::to_string(i) + "]";
    c.Require(b.min_xy_m.allFinite() && b.max_xy_m.allFinite() && (b.min_xy_m.array() < b.max_xy_m.array()).all(),
              f + ".min_xy_m", FieldChecker::Format(b.min_xy_m.x()) + ", " + FieldChecker::Format(b.min_xy_m.y()),
              "must be below max_xy_m in both coordinates");
    c.Positive(f + ".height_m", b.height_m);
  }
  for (std::size_t i = 0; i < cylinders.size(); ++i) {
    const CylinderObstacle& y = cylinders[i];
    const std::string f = "cylinders[" + std::to_string(i) + "]";
    c.Require(y.center_xy_m.allFinite(), f + ".center_xy_m", "", "must be finite");
    c.Positive(f + ".radius_m", y.radius_m);
    c.Positive(f + ".height_m", y.height_m);
  }
  c.NonNegative("blocked_loss_db", blocked_loss_db);
  c.NonNegative("loss_db_per_m", loss_db_per_m);
  c.NonNegative("safety_radius_m", safety_radius_m);
}

void EnvironmentParams::Validate() const { ValidateByCheck("EnvironmentParams", *this); }

double EnvironmentParams::EstimatedVoxels() const {
  if (!(resolution_m > 0.0)) return 0.0;
  // Voxel centers in [lo, hi] along one axis (at most; Environment's fill walks them).
  auto along = [this](double lo, double hi) { return std::max(0.0, std::floor((hi - lo) / resolution_m) + 1.0); };
  double n = 0.0;
  for (const BoxObstacle& b : boxes) {
    n += along(b.min_xy_m.x(), b.max_xy_m.x()) * along(b.min_xy_m.y(), b.max_xy_m.y()) * along(0.0, b.height_m);
  }
  for (const CylinderObstacle& c : cylinders) {
    const double side = along(-c.radius_m, c.radius_m);
    n += side * side * along(0.0, c.height_m);
  }
  return n;
}

bool EnvironmentParams::operator==(const EnvironmentParams& o) const {
  auto same_box = [](const BoxObstacle& a, const BoxObstacle& b) {
    return a.min_xy_m == b.min_xy_m && a.max_xy_m == b.max_xy_m && a.height_m == b.height_m;
  };
  auto same_cylinder = [](const CylinderObstacle& a, const CylinderObstacle& b) {
    return a.center_xy_m == b.center_xy_m && a.radius_m == b.radius_m && a.height_m == b.height_m;
  };
  return resolution_m == o.resolution_m && map_file == o.map_file && blocked_loss_db == o.blocked_loss_db &&
         loss_db_per_m == o.loss_db_per_m && safety_radius_m == o.safety_radius_m &&
         std::equal(boxes.begin(), boxes.end(), o.boxes.begin(), o.boxes.end(), same_box) &&
         std::equal(cylinders.begin(), cylinders.end(), o.cylinders.begin(), o.cylinders.end(), same_cylinder);
}

Environment::Environment(const EnvironmentParams& params, const octomap::OcTree* loaded)
    : params_((params.Validate(), params)), tree_(std::make_unique<octomap::OcTree>(params.resolution_m)) {
  const double res = params_.resolution_m;
  const float occupied = tree_->getClampingThresMaxLog();
  // Every voxel whose center lies inside the solid: walk the voxel centers
  // of its bounding box (centers sit at (k + 1/2) res in OctoMap's grid).
  // Returns the number of voxels set.
  auto fill = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, auto&& inside) {
    auto first = [&](double v) { return (std::ceil(v / res - 0.5) + 0.5) * res; };
    long set = 0;
    for (double x = first(lo.x()); x <= hi.x(); x += res) {
      for (double y = first(lo.y()); y <= hi.y(); y += res) {
        if (!inside(x, y)) continue;
        for (double z = first(lo.z()); z <= hi.z(); z += res, ++set) tree_->setNodeValue(x, y, z, occupied, true);
      }
    }
    return set;
  };
  // A solid thinner than a voxel could hold no voxel center and silently
  // vanish from the map (no blockage, no collision): refuse it instead.
  const auto vanished = [&](const std::string& what) {
    throw std::invalid_argument("Environment: " + what + " contains no voxel center at resolution_m = " +
                                FieldChecker::Format(res) +
                                " m, so it would be missing from the map: make it at least a voxel wide and "
                                "high, or lower resolution_m");
  };
  for (std::size_t i = 0; i < params_.boxes.size(); ++i) {
    const BoxObstacle& b = params_.boxes[i];
    if (fill({b.min_xy_m.x(), b.min_xy_m.y(), 0.0}, {b.max_xy_m.x(), b.max_xy_m.y(), b.height_m},
             [](double, double) { return true; }) == 0) {
      vanished("environment.boxes[" + std::to_string(i) + "]");
    }
  }
  for (std::size_t i = 0; i < params_.cylinders.size(); ++i) {
    const CylinderObstacle& c = params_.cylinders[i];
    const Eigen::Vector2d o = c.center_xy_m;
    if (fill({o.x() - c.radius_m, o.y() - c.radius_m, 0.0}, {o.x() + c.radius_m, o.y() + c.radius_m, c.height_m},
             [&](double x, double y) { return std::hypot(x - o.x(), y - o.y()) <= c.radius_m; }) == 0) {
      vanished("environment.cylinders[" + std::to_string(i) + "]");
    }
  }
  if (loaded) {
    // Every voxel of ours that a loaded leaf overlaps is occupied: a coarse
    // leaf fills the voxels it covers, and a leaf finer than our voxels
    // (a scanned surface) still marks the voxel it lies in, rather than
    // vanishing whenever it misses a voxel center. (eps keeps a leaf that
    // only touches a voxel's face from marking it.)
    const double eps = 1e-9 * res;
    for (auto it = loaded->begin_leafs(); it != loaded->end_leafs(); ++it) {
      if (!loaded->isNodeOccupied(*it)) continue;
      const double half = it.getSize() / 2.0;
      const octomap::point3d c = it.getCoordinate();
      const Eigen::Vector3d reach = Eigen::Vector3d::Constant(half + res / 2.0 - eps);
      const Eigen::Vector3d center(c.x(), c.y(), c.z());
      fill(center - reach, center + reach, [](double, double) { return true; });
    }
  }
  tree_->updateInnerOccupancy();
  for (auto it = tree_->begin_leafs(); it != tree_->end_leafs(); ++it) {
    if (tree_->isNodeOccupied(*it)) occupied_voxels_ += std::lround(std::pow(it.getSize() / res, 3));
  }
  if (occupied_voxels_ > 0) columns_ = std::make_unique<const Columns>(*tree_);
  blocked_factor_ = std::pow(10.0, -params_.blocked_loss_db / 10.0);
}

Environment::Columns::Columns(const octomap::OcTree& tree)
    : res_m(tree.getResolution()), key_offset(tree.coordToKey(0.0)) {
  const unsigned depth = tree.getTreeDepth();
  // The key range [lo, hi] of each occupied leaf, a pruned one covering
  // several voxels.
  auto for_each_leaf = [&](auto&& f) {
    for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
      if (!tree.isNodeOccupied(*it)) continue;
      const octomap::OcTreeKey k = it.getIndexKey();
      const int n = 1 << (depth - it.getDepth());
      f(it.getDepth() == depth, std::array<int, 3>{k[0], k[1], k[2]}, n);
    }
  };
  for (int i = 0; i < 3; ++i) {
    min_key[i] = std::numeric_limits<int>::max();
    max_key[i] = std::numeric_limits<int>::min();
  }
  for_each_leaf([&](bool finest, const std::array<int, 3>& k, int n) {
    all_finest = all_finest && finest;
    for (int i = 0; i < 3; ++i) {
      min_key[i] = std::min(min_key[i], k[i]);
      max_key[i] = std::max(max_key[i], k[i] + n - 1);
    }
  });
  kx0 = min_key[0];
  ky0 = min_key[1];
  auto count = [&](int s) {
    return (static_cast<long>((max_key[0] - kx0) >> s) + 1) * (static_cast<long>((max_key[1] - ky0) >> s) + 1);
  };
  while (count(shift) > kMaxCells) ++shift;
  nx = ((max_key[0] - kx0) >> shift) + 1;
  ny = ((max_key[1] - ky0) >> shift) + 1;
  tnx = (nx + kTile - 1) / kTile;
  tny = (ny + kTile - 1) / kTile;
  cells.assign(static_cast<std::size_t>(nx) * ny, Span{});
  tiles.assign(static_cast<std::size_t>(tnx) * tny, Span{});
  stride_y = max_key[0] - min_key[0] + 1;
  stride_z = stride_y * (max_key[1] - min_key[1] + 1);
  const long voxels = stride_z * (max_key[2] - min_key[2] + 1);
  if (voxels <= kMaxBits) bits.assign(static_cast<std::size_t>((voxels + 63) / 64), 0);
  for_each_leaf([&](bool, const std::array<int, 3>& k, int n) {
    for (int cy = (k[1] - ky0) >> shift; cy <= (k[1] + n - 1 - ky0) >> shift; ++cy) {
      for (int cx = (k[0] - kx0) >> shift; cx <= (k[0] + n - 1 - kx0) >> shift; ++cx) {
        cells[static_cast<std::size_t>(cy) * nx + cx].Add(k[2], k[2] + n - 1);
        tiles[static_cast<std::size_t>(cy / kTile) * tnx + cx / kTile].Add(k[2], k[2] + n - 1);
      }
    }
    if (bits.empty()) return;
    for (int z = k[2]; z < k[2] + n; ++z) {
      for (int y = k[1]; y < k[1] + n; ++y) {
        for (int x = k[0]; x < k[0] + n; ++x) {
          const long i = (z - min_key[2]) * stride_z + (y - min_key[1]) * stride_y + (x - min_key[0]);
          bits[static_cast<std::size_t>(i >> 6)] |= std::uint64_t{1} << (i & 63);
        }
      }
    }
  });
}

bool Environment::Columns::RayMayHit(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  if (!a.allFinite() || !b.allFinite()) return true;
  // OctoMap walks the float segment with a float direction: the voxels it
  // visits lie within a few float epsilons of the coordinates' size of the
  // segment P(a) -> P(b). The margin is ~100 times that.
  const Line l(Pd(a), Pd(b));
  const double margin = 1e-4 * res_m + 1e-5 * std::max(l.o.cwiseAbs().maxCoeff(), (l.o + l.d).cwiseAbs().maxCoeff());
  double u0 = 0.0, u1 = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (!l.Clip(i, Edge_m(min_key[i]) - margin, Edge_m(max_key[i] + 1) + margin, u0, u1)) return false;
  }
  const double x0 = Edge_m(kx0), y0 = Edge_m(ky0), c = cell_m();
  return Walk(l, u0, u1, margin, x0, y0, c * kTile, 0, tnx - 1, 0, tny - 1, [&](int ti, int tj, double v0, double v1) {
    if (!ZOverlaps(tiles[static_cast<std::size_t>(tj) * tnx + ti], l.At(2, v0), l.At(2, v1), margin)) return false;
    return Walk(l, v0, v1, margin, x0, y0, c, ti * kTile, std::min(nx - 1, ti * kTile + kTile - 1), tj * kTile,
                std::min(ny - 1, tj * kTile + kTile - 1), [&](int i, int j, double w0, double w1) {
                  return ZOverlaps(cells[static_cast<std::size_t>(j) * nx + i], l.At(2, w0), l.At(2, w1), margin);
                });
  });
}

Environment::Columns::RayVoxelsResult Environment::Columns::RayVoxels(const octomap::OcTree& tree,
                                                                      const Eigen::Vector3d& a,
                                                                      const Eigen::Vector3d& b, double radius_m,
                                                                      const std::span<const std::uint32_t>* near) const {
  RayVoxelsResult out;
  // Voxel by voxel needs the bits and columns one voxel wide.
  if (bits.empty() || shift != 0 || !a.allFinite() || !b.allFinite() || !(radius_m >= 0.0)) return out;
  const bool fat = radius_m > 0.0;
  // The ends' keys, when a verdict needs them (a ray with an end outside
  // the key range is the walk's to answer: it counts as free).
  octomap::OcTreeKey key_a, key_end;
  int keys = 0;  // 0: not yet, 1: both in range, -1: not
  auto keys_in_range = [&] {
    if (keys == 0) {
      keys = tree.coordToKeyChecked(P(a), key_a) && tree.coordToKeyChecked(P(b), key_end) ? 1 : -1;
      // Every b' in range: the square's corners (the range is a box).
      octomap::OcTreeKey k;
      for (int c = 0; fat && keys > 0 && c < 4; ++c) {
        const Eigen::Vector3d corner(b.x() + (c & 1 ? radius_m : -radius_m), b.y() + (c & 2 ? radius_m : -radius_m), b.z());
        if (!corner.allFinite() || !tree.coordToKeyChecked(P(corner), k)) keys = -1;
      }
    }
    return keys > 0;
  };
  // The walk follows P(a) + t u (u the float unit direction) and crosses a
  // face when t passes the face's rounded position: its path stays within a
  // few float epsilons of the coordinates' size of the segment P(a) -> P(b),
  // ~100 times less than RayMayHit's margin. So it visits no voxel that the
  // segment widened by the margin misses. It stops (before visiting) at the
  // end's key, or in the voxel it reaches last when that one's next face
  // lies past the end by the walk's rounding: either way a voxel whose box
  // widened by the margin holds P(b) ("at the end"). Every other voxel whose
  // box shrunk by the margin the segment crosses, it visits: in there its
  // count of face crossings per axis is exact, and it is too far from the
  // end's voxels to have stopped in one of them before. And past the last
  // occupied voxel it may visit, it visits free ones only.
  const Line l(Pd(a), Pd(b));
  // (0 + radius_m and + 0 * radius_m: the single ray's margin to the bit.)
  const double margin =
      1e-4 * res_m + 1e-5 * (std::max(l.o.cwiseAbs().maxCoeff(), (l.o + l.d).cwiseAbs().maxCoeff()) + radius_m) +
      std::numbers::sqrt2 * radius_m;
  const bool deep_possible = 2.0 * margin < res_m;
  double u0 = 0.0, u1 = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (!l.Clip(i, Edge_m(min_key[i]) - margin, Edge_m(max_key[i] + 1) + margin, u0, u1)) {
      out.verdict = RayVerdict::kClear;
      return out;
    }
  }
  // The part [t0, t1] of the segment in voxel k's box widened by w (w < 0:
  // shrunk); false when none.
  auto meets = [&](const octomap::OcTreeKey& k, double w, double& t0, double& t1) {
    t0 = 0.0;
    t1 = 1.0;
    for (int i = 0; i < 3; ++i) {
      if (!l.Clip(i, Edge_m(k[i]) - w, Edge_m(k[i] + 1) + w, t0, t1)) return false;
    }
    return true;
  };
  const Eigen::Vector3d end = l.o + l.d;
  // The end's voxel, passed over by the walk: for a fat ray only when every
  // b' lies in it, by more than the margin in x and y (all share b's z).
  auto end_voxel = [&](const octomap::OcTreeKey& k) {
    if (k != key_end) return false;
    if (!fat) return true;
    for (int i = 0; i < 2; ++i) {
      if (end[i] - margin < Edge_m(k[i]) || end[i] + margin >= Edge_m(k[i] + 1)) return false;
    }
    return true;
  };
  auto at_end = [&](const octomap::OcTreeKey& k) {
    for (int i = 0; i < 3; ++i) {
      if (end[i] < Edge_m(k[i]) - margin || end[i] > Edge_m(k[i] + 1) + margin) return false;
    }
    return true;
  };
  // Where the segment first comes near an occupied voxel the walk may visit
  // (below) or a voxel at the end (where the walk may stop; after the
  // walk, and only when it is needed): up to there the walk visits free
  // voxels only, and goes on.
  double first_u = 1.0, last_u = 0.0, t0 = 0.0, t1 = 0.0;
  bool unknown = false;
  // (Clamped: far ends make z, and so the margin, huge.)
  auto key_of = [&](double z) {
    return FloorToInt(std::clamp(z / res_m, -1.0 - key_offset, double(max_key[2] + 1 - key_offset))) + key_offset;
  };
  // One column (i, j) over the part [w0, w1] of the segment that comes
  // within the margin of it; true stops: blocked, or keys out of range.
  auto column = [&](int i, int j, double w0, double w1) {
    const Span& span = cells[static_cast<std::size_t>(j) * nx + i];
    const double za = l.At(2, w0), zb = l.At(2, w1);
    if (!ZOverlaps(span, za, zb, margin)) return false;
    const int kz_lo = std::max<int>(span.bottom, key_of(std::min(za, zb) - margin));
    const int kz_hi = std::min<int>(span.top, key_of(std::max(za, zb) + margin));
    for (int kz = kz_lo; kz <= kz_hi; ++kz) {
      const octomap::OcTreeKey k(static_cast<octomap::key_type>(kx0 + i), static_cast<octomap::key_type>(ky0 + j),
                                 static_cast<octomap::key_type>(kz));
      if (!Occupied(tree, k)) continue;
      if (!keys_in_range()) return true;  // stops the walk: no verdict
      if (end_voxel(k) || !meets(k, margin, t0, t1)) continue;
      double s0 = 0.0, s1 = 0.0;
      // (A voxel shrunk by a fat ray's margin of half a voxel or more is
      // empty: Clip would take the reversed slab for one.)
      if (deep_possible && !at_end(k) && meets(k, -margin, s0, s1)) return true;  // the walk passes through it
      unknown = true;
      first_u = std::min(first_u, t0);
      last_u = std::max(last_u, t1);
    }
    return false;
  };
  const double x0 = Edge_m(kx0), y0 = Edge_m(ky0), c = cell_m();
  bool blocked = false;
  if (near != nullptr) {
    // Only the columns the caller's hull met (in any order: a verdict
    // does not depend on it), each over its part of the segment.
    for (const std::uint32_t index : *near) {
      const int i = static_cast<int>(index % static_cast<std::uint32_t>(nx));
      const int j = static_cast<int>(index / static_cast<std::uint32_t>(nx));
      double w0 = u0, w1 = u1;
      if (!l.Clip(0, x0 + i * c - margin, x0 + (i + 1) * c + margin, w0, w1) ||
          !l.Clip(1, y0 + j * c - margin, y0 + (j + 1) * c + margin, w0, w1)) {
        continue;
      }
      if (column(i, j, w0, w1)) {
        blocked = true;
        break;
      }
    }
  } else {
    blocked =
        Walk(l, u0, u1, margin, x0, y0, c * kTile, 0, tnx - 1, 0, tny - 1, [&](int ti, int tj, double v0, double v1) {
          if (!ZOverlaps(tiles[static_cast<std::size_t>(tj) * tnx + ti], l.At(2, v0), l.At(2, v1), margin)) {
            return false;
          }
          return Walk(l, v0, v1, margin, x0, y0, c, ti * kTile, std::min(nx - 1, ti * kTile + kTile - 1), tj * kTile,
                      std::min(ny - 1, tj * kTile + kTile - 1), column);
        });
  }
  if (keys < 0) return out;
  if (blocked) {
    out.verdict = RayVerdict::kBlocked;
  } else if (!unknown) {
    out.verdict = RayVerdict::kClear;
  } else if (!fat) {
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const octomap::OcTreeKey k(static_cast<octomap::key_type>(key_end[0] + dx),
                                     static_cast<octomap::key_type>(key_end[1] + dy),
                                     static_cast<octomap::key_type>(key_end[2] + dz));
          if (at_end(k) && meets(k, margin, t0, t1)) first_u = std::min(first_u, t0);
        }
      }
    }
    // Metres along the walk, less (plus) a few margins for its rounding.
    out.skip_to_m = first_u * l.d.norm() - 4.0 * margin;
    out.stop_after_m = last_u * l.d.norm() + 4.0 * margin;
  }
  return out;
}

namespace {

// Whether the hull of apex (height h > 0) and the ground rectangle
// [lx, hx] x [ly, hy] meets the box [x0, x1] x [y0, y1] x [z0, z1]. The hull's
// section at height z = t h is the rectangle moved toward the apex,
// [t ax + (1 - t) lx, t ax + (1 - t) hx] (and y): each overlap condition is
// linear in t, so the test is the intersection of t-intervals.
bool HullMeetsBox(const Eigen::Vector3d& apex, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double x0,
                  double x1, double y0, double y1, double z0, double z1) {
  double t0 = std::max(0.0, z0 / apex.z()), t1 = std::min(1.0, z1 / apex.z());
  // a + b t <= c for t in [t0, t1].
  auto clip = [&](double a, double b, double c) {
    if (b > 0) {
      t1 = std::min(t1, (c - a) / b);
    } else if (b < 0) {
      t0 = std::max(t0, (c - a) / b);
    } else if (a > c) {
      t1 = -1.0;
    }
  };
  for (int i = 0; i < 2; ++i) {
    const double lo_b = i == 0 ? x0 : y0, hi_b = i == 0 ? x1 : y1;
    // lower edge l(t) = lo + t (apex - lo) <= hi_b; upper edge u(t) = hi + t (apex - hi) >= lo_b.
    clip(lo[i], apex[i] - lo[i], hi_b);
    clip(-hi[i], -(apex[i] - hi[i]), -lo_b);
  }
  return t0 <= t1;
}

}  // namespace

// The x extent [xl, xh] of the shadow of a hull (the convex hull of apex
// and the rectangle [lo, hi]) within the band y in [ya, yb]; false when the
// band misses it. The extremes of a convex polygon cut by a band lie on its
// edges: the rectangle's, which the band cuts to [lo.x, hi.x] where it
// meets [lo.y, hi.y], and the apex's tangents, among its segments to the
// four corners.
bool ShadowXRange(const Eigen::Vector2d& apex, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double ya,
                  double yb, double& xl, double& xh) {
  xl = std::numeric_limits<double>::infinity();
  xh = -xl;
  if (lo.y() <= yb && hi.y() >= ya) {
    xl = lo.x();
    xh = hi.x();
  }
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d q(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y());
    const double dy = q.y() - apex.y();
    double t0 = 0.0, t1 = 1.0;
    if (dy == 0.0) {
      if (apex.y() < ya || apex.y() > yb) continue;
    } else {
      double ta = (ya - apex.y()) / dy, tb = (yb - apex.y()) / dy;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) continue;
    }
    const double x_a = apex.x() + t0 * (q.x() - apex.x()), x_b = apex.x() + t1 * (q.x() - apex.x());
    xl = std::min({xl, x_a, x_b});
    xh = std::max({xh, x_a, x_b});
  }
  return xl <= xh;
}

template <typename F>
bool Environment::Columns::VisitHullColumns(const Eigen::Vector3d& apex, const Eigen::Vector2d& lo,
                                            const Eigen::Vector2d& hi, double margin, F&& on_column) const {
  const double x0 = Edge_m(kx0), y0 = Edge_m(ky0), c = cell_m(), tc = c * kTile;
  auto meets = [&](const ColumnBox& b) {
    return HullMeetsBox(apex, lo, hi, b.x0 - margin, b.x1 + margin, b.y0 - margin, b.y1 + margin, b.z0 - margin,
                        b.z1 + margin);
  };
  auto box = [&](const Span& s, double xa, double xb, double ya, double yb) {
    return ColumnBox{xa, xb, ya, yb, Edge_m(s.bottom), Edge_m(s.top + 1)};
  };
  // The columns under the hull's bounding box (widened by the margin), as
  // far as they come near the hull's ground shadow (apex and rectangle): a
  // column whose square misses the shadow by more than the margin cannot
  // meet the hull. Rows of tiles and of columns are cut to the shadow's x
  // extent in the row's band widened by twice the margin, so that no column
  // the box test would take is skipped, and the box test alone decides, as
  // over the whole bounding box: the answers are the same.
  const Eigen::Vector2d apex_xy = apex.head<2>();
  const double pad = 2.0 * margin;
  const double bx0 = std::min(apex.x(), lo.x()) - margin, bx1 = std::max(apex.x(), hi.x()) + margin;
  const double by0 = std::min(apex.y(), lo.y()) - margin, by1 = std::max(apex.y(), hi.y()) + margin;
  const int tj0 = std::max(0, FloorToInt((by0 - y0) / tc)), tj1 = std::min(tny - 1, FloorToInt((by1 - y0) / tc));
  double xl = 0.0, xh = 0.0;
  for (int tj = tj0; tj <= tj1; ++tj) {
    if (!ShadowXRange(apex_xy, lo, hi, y0 + tj * tc - pad, y0 + (tj + 1) * tc + pad, xl, xh)) continue;
    const double xa = std::max(bx0, xl - pad), xb = std::min(bx1, xh + pad);
    if (xa > xb) continue;
    const int ti0 = std::max(0, FloorToInt((xa - x0) / tc)), ti1 = std::min(tnx - 1, FloorToInt((xb - x0) / tc));
    // Each column row's extent, once per tile row (its tiles share them).
    std::array<double, 2 * kTile> row_x;
    unsigned rows_known = 0, rows_met = 0;
    for (int ti = ti0; ti <= ti1; ++ti) {
      const Span& t = tiles[static_cast<std::size_t>(tj) * tnx + ti];
      if (t.empty() || !meets(box(t, x0 + ti * tc, x0 + (ti + 1) * tc, y0 + tj * tc, y0 + (tj + 1) * tc))) continue;
      for (int j = tj * kTile; j < std::min(ny, (tj + 1) * kTile); ++j) {
        const int r = j - tj * kTile;
        if (!(rows_known >> r & 1U)) {
          rows_known |= 1U << r;
          if (ShadowXRange(apex_xy, lo, hi, y0 + j * c - pad, y0 + (j + 1) * c + pad, row_x[2 * r], row_x[2 * r + 1])) {
            rows_met |= 1U << r;
          }
        }
        if (!(rows_met >> r & 1U)) continue;
        const double ca = std::max(bx0, row_x[2 * r] - pad), cb = std::min(bx1, row_x[2 * r + 1] + pad);
        if (ca > cb) continue;
        const int i_lo = std::max(ti * kTile, FloorToInt(std::clamp((ca - x0) / c, -1.0, double(nx))));
        const int i_hi =
            std::min(std::min(nx - 1, (ti + 1) * kTile - 1), FloorToInt(std::clamp((cb - x0) / c, -1.0, double(nx))));
        for (int i = i_lo; i <= i_hi; ++i) {
          const Span& s = cells[static_cast<std::size_t>(j) * nx + i];
          if (s.empty()) continue;
          const ColumnBox b = box(s, x0 + i * c, x0 + (i + 1) * c, y0 + j * c, y0 + (j + 1) * c);
          if (meets(b) && on_column(b, static_cast<std::uint32_t>(j * nx + i))) return true;
        }
      }
    }
  }
  return false;
}

double Environment::Columns::HullMargin_m(const Eigen::Vector3d& apex, const Eigen::Vector2d& lo,
                                          const Eigen::Vector2d& hi) const {
  // The ray walk's margin (RayMayHit): the voxels OctoMap visits lie within
  // float rounding of the segment.
  const double size = std::max({apex.cwiseAbs().maxCoeff(), lo.cwiseAbs().maxCoeff(), hi.cwiseAbs().maxCoeff()});
  return 1e-4 * res_m + 1e-5 * size;
}

bool Environment::Columns::HullMayHit(const Eigen::Vector3d& apex, const Eigen::Vector2d& lo,
                                      const Eigen::Vector2d& hi) const {
  if (!(apex.z() > 0.0) || !apex.allFinite() || !lo.allFinite() || !hi.allFinite()) return true;
  const double margin = HullMargin_m(apex, lo, hi);
  return VisitHullColumns(apex, lo, hi, margin,
                          [](const ColumnBox&, std::uint32_t) { return true; });  // the first decides
}

bool Environment::Columns::NearOccupied(const octomap::OcTree& tree, const Eigen::Vector3d& p, double radius_m,
                                        const octomap::OcTreeKey& lo, const octomap::OcTreeKey& hi) const {
  if (!all_finest) return true;
  // The test of the leaf loop, for the one-voxel leaves it would visit.
  const double half_diagonal = tree.getNodeSize(tree.getTreeDepth()) * std::sqrt(3.0) / 2.0;
  const double bound = radius_m + half_diagonal;
  if (!(bound >= 0.0)) return false;  // a distance is never below it
  // Only to skip voxels: looser than the exact test by far more than its rounding.
  const double skip = bound * (1.0 + 1e-9) + 1e-9, skip2 = skip * skip;
  // Voxel centers are float, and the key bounds below have half a voxel to
  // spare besides.
  const double z_pad = 1e-6 * (1.0 + std::abs(p.z()) + skip);
  const int x_lo = std::max<int>(lo[0], min_key[0]), x_hi = std::min<int>(hi[0], max_key[0]);
  const int y_lo = std::max<int>(lo[1], min_key[1]), y_hi = std::min<int>(hi[1], max_key[1]);
  const int z_lo = std::max<int>(lo[2], min_key[2]), z_hi = std::min<int>(hi[2], max_key[2]);
  if (x_lo > x_hi || y_lo > y_hi || z_lo > z_hi) return false;
  auto key_of = [&](double v) {
    return FloorToInt(std::clamp(v / res_m + key_offset, double(z_lo) - 1, double(z_hi) + 1));
  };
  static_assert(kTile == 8, "tiles are 2^3 columns wide");
  const int ts = shift + 3;
  for (int ty = (y_lo - ky0) >> ts; ty <= (y_hi - ky0) >> ts; ++ty) {
    for (int tx = (x_lo - kx0) >> ts; tx <= (x_hi - kx0) >> ts; ++tx) {
      if (!tiles[static_cast<std::size_t>(ty) * tnx + tx].Overlaps(z_lo, z_hi)) continue;
      const int ky_end = std::min(y_hi, ky0 + ((ty + 1) << ts) - 1);
      const int kx_end = std::min(x_hi, kx0 + ((tx + 1) << ts) - 1);
      for (int ky = std::max(y_lo, ky0 + (ty << ts)); ky <= ky_end; ++ky) {
        const double dy = static_cast<float>(tree.keyToCoord(static_cast<octomap::key_type>(ky))) - p.y();
        if (dy * dy > skip2) continue;
        for (int kx = std::max(x_lo, kx0 + (tx << ts)); kx <= kx_end; ++kx) {
          const Span& s = *CellAt(kx, ky);
          if (!s.Overlaps(z_lo, z_hi)) continue;
          const double dx = static_cast<float>(tree.keyToCoord(static_cast<octomap::key_type>(kx))) - p.x();
          const double dxy2 = dx * dx + dy * dy;
          if (dxy2 > skip2) continue;
          const double dz = std::sqrt(skip2 - dxy2) + z_pad;
          const int kz_end = std::min({z_hi, int(s.top), key_of(p.z() + dz)});
          for (int kz = std::max({z_lo, int(s.bottom), key_of(p.z() - dz)}); kz <= kz_end; ++kz) {
            const octomap::OcTreeKey k(static_cast<octomap::key_type>(kx), static_cast<octomap::key_type>(ky),
                                       static_cast<octomap::key_type>(kz));
            if (!Occupied(tree, k)) continue;
            const octomap::point3d c = tree.keyToCoord(k);
            if ((Eigen::Vector3d(c.x(), c.y(), c.z()) - p).norm() <= radius_m + half_diagonal) return true;
          }
        }
      }
    }
  }
  return false;
}

std::vector<std::pair<double, double>> Environment::Columns::HotIntervals(const Eigen::Vector3d& a,
                                                                          const Eigen::Vector3d& b,
                                                                          double reach_m) const {
  std::vector<std::pair<double, double>> hot;
  // The samples a + (b - a) i / n and their float boxes stray from the
  // segment and its reach by rounding only; the margin covers that.
  const Line l(a, b);
  const double margin =
      reach_m + 1e-4 * res_m + 1e-5 * (std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff()) + std::abs(reach_m));
  double u0 = 0.0, u1 = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (!l.Clip(i, Edge_m(min_key[i]) - margin, Edge_m(max_key[i] + 1) + margin, u0, u1)) return hot;
  }
  const double x0 = Edge_m(kx0), y0 = Edge_m(ky0), c = cell_m();
  Walk(l, u0, u1, margin, x0, y0, c * kTile, 0, tnx - 1, 0, tny - 1, [&](int ti, int tj, double v0, double v1) {
    if (!ZOverlaps(tiles[static_cast<std::size_t>(tj) * tnx + ti], l.At(2, v0), l.At(2, v1), margin)) return false;
    Walk(l, v0, v1, margin, x0, y0, c, ti * kTile, std::min(nx - 1, ti * kTile + kTile - 1), tj * kTile,
         std::min(ny - 1, tj * kTile + kTile - 1), [&](int i, int j, double w0, double w1) {
           if (!ZOverlaps(cells[static_cast<std::size_t>(j) * nx + i], l.At(2, w0), l.At(2, w1), margin)) return false;
           // Neighbouring cells mostly overlap in t: merging them now keeps the sort short.
           if (!hot.empty() && w0 <= hot.back().second && w1 >= hot.back().first) {
             hot.back() = {std::min(hot.back().first, w0), std::max(hot.back().second, w1)};
           } else {
             hot.emplace_back(w0, w1);
           }
           return false;
         });
    return false;
  });
  std::sort(hot.begin(), hot.end());
  std::size_t n = 0;
  for (const auto& h : hot) {
    if (n > 0 && h.first <= hot[n - 1].second) {
      hot[n - 1].second = std::max(hot[n - 1].second, h.second);
    } else {
      hot[n++] = h;
    }
  }
  hot.resize(n);
  return hot;
}

Environment::~Environment() = default;

double Environment::max_top_m() const {
  return columns_ ? columns_->Edge_m(columns_->max_key[2] + 1) : -std::numeric_limits<double>::infinity();
}

bool Environment::Blocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  return BlockedNear(a, b, nullptr);
}

bool Environment::BlockedNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                              const std::span<const std::uint32_t>* near) const {
  if (empty()) return false;
  // Voxel by voxel first: most rays near a wall pass it, or through it, by
  // more than the walk's rounding. The rest (a ray grazing a corner: a
  // shadow's edge, where a city's worst eve stands) walk only the part
  // that comes near an occupied voxel.
  const Columns::RayVoxelsResult voxels = columns_->RayVoxels(*tree_, a, b, 0.0, near);
  if (voxels.verdict != Columns::RayVerdict::kUnknown) return voxels.verdict == Columns::RayVerdict::kBlocked;
  if (voxels.skip_to_m <= 0.0 && !columns_->RayMayHit(a, b)) return false;
  bool hit = false;
  WalkRayKeys(
      *tree_, P(a), P(b),
      [&](const octomap::OcTreeKey& k) {
        hit = columns_->Occupied(*tree_, k);
        return hit;  // the first occupied voxel decides
      },
      voxels.skip_to_m, voxels.stop_after_m);
  return hit;
}

double Environment::OccupiedLength_m(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  if (empty() || !columns_->RayMayHit(a, b)) return 0.0;
  std::size_t hit = 0, size = 0;
  if (!WalkRayKeys(*tree_, P(a), P(b), [&](const octomap::OcTreeKey& k) {
        ++size;
        hit += columns_->Occupied(*tree_, k);
        return false;
      }) ||
      size == 0) {
    return 0.0;
  }
  return (b - a).norm() * static_cast<double>(hit) / static_cast<double>(size);
}

bool Environment::NearColumns(const Eigen::Vector3d& apex, const Eigen::Vector2d& lo_xy, const Eigen::Vector2d& hi_xy,
                              std::vector<std::uint32_t>& out) const {
  // (The voxel test needs the voxel bits and columns one voxel wide.)
  if (empty() || columns_->bits.empty() || columns_->shift != 0) return false;
  if (!(apex.z() > 0.0) || !apex.allFinite() || !lo_xy.allFinite() || !hi_xy.allFinite()) return false;
  // Twice the ray's margin: a ray's float segment, from the float ends,
  // strays from the hull by float rounding (~1e-5 m at 200 m), far less
  // than the margin (>= 1e-4 m); its voxel test looks within its margin.
  const double margin = 2.0 * columns_->HullMargin_m(apex, lo_xy, hi_xy);
  columns_->VisitHullColumns(apex, lo_xy, hi_xy, margin, [&](const Columns::ColumnBox&, std::uint32_t index) {
    out.push_back(index);
    return false;  // all of them
  });
  return true;
}

double Environment::LinkPowerFactor(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    std::span<const std::uint32_t> near) const {
  if (empty()) return 1.0;
  if (params_.loss_db_per_m > 0.0) return LinkPowerFactor(a, b);
  return BlockedNear(a, b, &near) ? blocked_factor_ : 1.0;
}

bool Environment::LinkPowerFactorNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m,
                                      double& factor, const std::span<const std::uint32_t>* near) const {
  if (empty()) {
    factor = 1.0;
    return true;
  }
  if (params_.loss_db_per_m > 0.0) return false;
  const Columns::RayVerdict v = columns_->RayVoxels(*tree_, a, b, radius_m, near).verdict;
  if (v == Columns::RayVerdict::kUnknown) return false;
  factor = v == Columns::RayVerdict::kBlocked ? blocked_factor_ : 1.0;
  return true;
}

double Environment::LinkPowerFactor(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
  if (empty()) return 1.0;
  if (params_.loss_db_per_m > 0.0) return std::pow(10.0, -params_.loss_db_per_m * OccupiedLength_m(a, b) / 10.0);
  return Blocked(a, b) ? blocked_factor_ : 1.0;
}

bool Environment::HullClear(const Eigen::Vector3d& apex, const Eigen::Vector2d& lo_xy,
                            const Eigen::Vector2d& hi_xy) const {
  return empty() || !columns_->HullMayHit(apex, lo_xy, hi_xy);
}

double Environment::MinLinkPowerFactor(double length_m) const {
  if (empty()) return 1.0;
  // OccupiedLength_m never exceeds the segment's length.
  if (params_.loss_db_per_m > 0.0) return std::pow(10.0, -params_.loss_db_per_m * length_m / 10.0);
  return std::min(1.0, std::pow(10.0, -params_.blocked_loss_db / 10.0));
}

bool Environment::InCollision(const Eigen::Vector3d& p, double radius_m) const {
  if (empty()) return false;
  const double reach = radius_m + params_.resolution_m * std::sqrt(3.0) / 2.0;
  const octomap::point3d lo(P(p - Eigen::Vector3d::Constant(reach))), hi(P(p + Eigen::Vector3d::Constant(reach)));
  // OctoMap's bbx iterator does not stop at an invalid box (it would visit
  // the root with a null tree): outside the map's range counts as free.
  octomap::OcTreeKey lo_key, hi_key;
  if (!tree_->coordToKeyChecked(lo, lo_key) || !tree_->coordToKeyChecked(hi, hi_key)) return false;
  if (!columns_->NearOccupied(*tree_, p, radius_m, lo_key, hi_key)) return false;
  if (columns_->all_finest) return true;  // NearOccupied was the exact test
  for (auto it = tree_->begin_leafs_bbx(lo, hi); it != tree_->end_leafs_bbx(); ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    const octomap::point3d c = it.getCoordinate();
    const double half_diagonal = it.getSize() * std::sqrt(3.0) / 2.0;
    if ((Eigen::Vector3d(c.x(), c.y(), c.z()) - p).norm() <= radius_m + half_diagonal) return true;
  }
  return false;
}

bool Environment::SegmentCollision(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m,
                                   Eigen::Vector3d* first) const {
  if (empty()) return false;
  const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * params_.resolution_m))));
  auto sample = [&](int i) {
    const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(i) / steps);
    if (!InCollision(p, radius_m)) return false;
    if (first) *first = p;
    return true;
  };
  const double reach = radius_m + params_.resolution_m * std::sqrt(3.0) / 2.0;
  if (!a.allFinite() || !b.allFinite() || !(reach >= 0.0) || !std::isfinite(reach)) {
    for (int i = 0; i <= steps; ++i) {
      if (sample(i)) return true;
    }
    return false;
  }
  // Only the samples near a column that reaches the segment's height can
  // collide; the rest are skipped, in order, so `first` stays the first.
  int next = 0;
  for (const auto& [t0, t1] : columns_->HotIntervals(a, b, reach)) {
    const int i_end = std::min(steps, static_cast<int>(std::ceil(t1 * steps)) + 1);
    for (int i = std::max(next, static_cast<int>(std::floor(t0 * steps)) - 1); i <= i_end; ++i) {
      if (sample(i)) return true;
    }
    next = std::max(next, i_end + 1);
  }
  return false;
}

}  // namespace uavsec
