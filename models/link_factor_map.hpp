#pragma once
/// @file
/// The map's power factor of every link from one fixed node to the ground,
/// proven per square ground cell where it can be (issue 15: the city's rays).
///
/// In a city every eve evaluation pays a ray from the UAV (each slot) and
/// one from the BS (each point): ~0.3 - 0.9 us against ~0.02 us of
/// arithmetic. A LinkFactorMap decides, once per cell, coarse cells first:
/// - **clear**: no occupied voxel meets the convex hull of the node and the
///   cell (Environment::HullClear), so every link from the node into the
///   cell has the factor exactly 1;
/// - **blocked** (fixed-loss maps only, loss_db_per_m = 0): every segment
///   from the node into the cell crosses the solid core of one of the
///   scenario's boxes or cylinders, so Environment::Blocked is true for
///   every link into the cell and its factor is exactly the blocked-link
///   loss. The core is the solid shrunk by half a voxel and kMargin_m (all
///   of it lies in voxels whose centres are inside the solid, which are
///   occupied), cut to z >= one voxel (never the eve's own voxel, which a
///   ray ignores) and below the node. The set of ground points a convex
///   core shadows from a point is convex (a central projection keeps
///   segments), so a cell is in the shadow when its four corners are;
///   Only where the node and the raster lie inside the octree's key range
///   (a ray with an end outside it counts as free).
/// - otherwise **unknown**: its points take the ray as before.
/// So the factor a user of the map applies is the ray's, bit for bit: the
/// map changes how fast a number is found, never the number
/// (tests/models/link_factor_map_test.cpp checks it against the ray over
/// random points and maps). Cells are tested slightly enlarged (by
/// kCellPadding_m), so a point that rounding puts in the neighbouring cell
/// is still inside the tested rectangle.
///
/// Immutable after construction, Lookup() const and thread safe; except that
/// a lazy map (Near::kLazy) fills in its lists in NearColumnsOf and Factor:
/// one thread at a time (the worst-case search's per-slot UAV map).

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "models/environment.hpp"

namespace uavsec {

class LinkFactorMap {
 public:
  /// Margin by which each tested cell exceeds its raster square [m]: far
  /// above the rounding of a point's cell index, far below any voxel.
  static constexpr double kCellPadding_m = 1e-6;
  /// Depth inside a solid's voxels that a blocked proof requires [m], plus
  /// 1e-5 of the coordinates' size: far above the ray walk's float rounding
  /// (~1e-4 m at 1 km).
  static constexpr double kMargin_m = 1e-2;
  static constexpr int kMaxLevels = 10;  // at most 1024 x 1024 cells

  /// An empty map: Lookup() knows nothing (every point takes the ray).
  LinkFactorMap() = default;

  /// How a map keeps, per undecided cell, the occupied columns that can
  /// come near a link into it (Environment::NearColumns), so that Factor's
  /// ray there tests only those: not at all; every cell's at construction
  /// (a map built once and asked often: the worst-case search's and Monte
  /// Carlo's BS maps); or a cell's on its first NearColumnsOf (a map rebuilt
  /// every slot, whose rays land in few of its cells: not thread safe).
  enum class Near { kNone, kEager, kLazy };

  /// The raster covers the square of half-width `half_width_m` around
  /// `center_xy_m` in cells of at most `cell_m` (the side is a power of two
  /// cells, at most 2^kMaxLevels, past which the cells grow); `node` is the
  /// BS or the UAV (z > 0); `near`: its near columns (above).
  /// @throws std::invalid_argument for a non-positive size or node height,
  ///   or a non-finite input.
  LinkFactorMap(const Environment& environment, const Eigen::Vector3d& node, const Eigen::Vector2d& center_xy_m,
                double half_width_m, double cell_m, Near near = Near::kNone);
  /// The same as constructing anew, reusing this map's storage (a search
  /// that maps every slot allocates nothing after its first).
  void Rebuild(const Environment& environment, const Eigen::Vector3d& node, const Eigen::Vector2d& center_xy_m,
               double half_width_m, double cell_m, Near near = Near::kNone);

  /// The link's power factor from the node to (x, y, 0) when the map proves
  /// it (exactly Environment::LinkPowerFactor), else false.
  bool Lookup(double x_m, double y_m, double& factor) const {
    std::size_t i;
    if (!CellOf(x_m, y_m, i)) return false;
    const unsigned s = (states_[i >> 5] >> (2 * (i & 31))) & 3u;
    if (s == kUnknown) return false;
    factor = s == kClear ? 1.0 : blocked_factor_;
    return true;
  }
  /// Whether a user with links from `node` should consult this map: false
  /// for no map or an empty one (the rays), true for one from `node`.
  /// @throws std::logic_error for a map from another node (a caller's bug:
  ///   its factors would be another link's).
  static bool Serves(const LinkFactorMap* links, const Eigen::Vector3d& node);

  /// The factor at (x, y, 0): the map's, or the ray's where it has none
  /// (over the cell's near columns when the map keeps them: the same value).
  double Factor(const Environment& environment, double x_m, double y_m) const {
    double f;
    if (Lookup(x_m, y_m, f)) return f;
    const Eigen::Vector3d p(x_m, y_m, 0.0);
    std::span<const std::uint32_t> near;
    return NearColumnsOf(environment, x_m, y_m, 0.0, near) ? environment.LinkPowerFactor(node_, p, near)
                                                            : environment.LinkPowerFactor(node_, p);
  }
  /// The near columns (Environment::NearColumns) of the undecided cell that
  /// holds the whole square [x - r, x + r] x [y - r, y + r]; false when the
  /// square is not in one such cell or the map keeps no lists.
  /// A lazy map computes the cell's list here: the span holds until the
  /// next call.
  bool NearColumnsOf(const Environment& environment, double x_m, double y_m, double radius_m,
                     std::span<const std::uint32_t>& near) const;

  /// Shares of the raster's cells proven clear and blocked (0 when empty).
  double clear_fraction() const { return Fraction(kClear); }
  double blocked_fraction() const { return Fraction(kBlocked); }
  /// Cell tests the construction made.
  long cell_tests() const { return cell_tests_; }
  int cells_per_side() const { return side_; }
  double cell_m() const { return cell_m_; }
  const Eigen::Vector3d& node() const { return node_; }

 private:
  static constexpr unsigned kUnknown = 0, kClear = 1, kBlocked = 2;
  // A solid's core: an axis-aligned box every point of which lies in an
  // occupied voxel at z >= one voxel.
  struct Core {
    Eigen::Vector3d lo, hi;
  };
  // The raster cell (i * side_ + j) that holds (x, y); false outside the
  // raster, and for NaN (every comparison with NaN is false).
  bool CellOf(double x_m, double y_m, std::size_t& cell) const {
    const double fx = (x_m - x0_m_) * inv_cell_, fy = (y_m - y0_m_) * inv_cell_;
    if (!(fx >= 0.0 && fx < side_ && fy >= 0.0 && fy < side_)) return false;
    cell = static_cast<std::size_t>(fx) * side_ + static_cast<std::size_t>(fy);
    return true;
  }
  // The rectangle Build tests for the size x size cells from (i0, j0):
  // theirs, enlarged by kCellPadding_m.
  void CellRectangle(int i0, int j0, int size, Eigen::Vector2d& lo, Eigen::Vector2d& hi) const {
    lo = {x0_m_ + i0 * cell_m_ - kCellPadding_m, y0_m_ + j0 * cell_m_ - kCellPadding_m};
    hi = {x0_m_ + (i0 + size) * cell_m_ + kCellPadding_m, y0_m_ + (j0 + size) * cell_m_ + kCellPadding_m};
  }
  void Build(const Environment& env, int i0, int j0, int size);
  bool Shadowed(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) const;
  void Fill(int i0, int j0, int size, unsigned state);
  double Fraction(unsigned state) const;

  Eigen::Vector3d node_{Eigen::Vector3d::Zero()};
  double x0_m_{0.0}, y0_m_{0.0};
  double cell_m_{1.0};
  double inv_cell_{1.0};
  int side_{0};
  long cell_tests_{0};
  double blocked_factor_{1.0};
  std::vector<Core> cores_;
  std::vector<std::uint64_t> states_;  // 2 bits per cell, cell (i, j) at i * side_ + j
  Near keep_near_{Near::kNone};
  static constexpr std::uint32_t kNotYet = 0xffffffffu;  // a lazy undecided cell's run, before its first use
  mutable std::vector<std::uint32_t> near_;  // the undecided cells' near columns, one run per cell
  mutable std::vector<std::pair<std::uint32_t, std::uint32_t>> near_runs_;  // per cell [begin, end) in near_; empty: none
};

}  // namespace uavsec
