#pragma once
/// @file
/// The true worst-case eve rate of a slot: max over the uncertainty disk
/// Theta = {(x, y, 0) : |(x, y) - qe~| <= eps} of log2(1 + gamma_e), with true
/// distances and array responses (paper eq. 7's max, not the bound of eq. 8).
///
/// gamma_e = S(q) / (J(q) + sigma^2): the BS signal S is smooth and the same
/// in every slot; the jamming J has isolated exact zeros (g_Je^H w_J = 0 is
/// two real equations in two unknowns) where the rate has a needle-like peak
/// only millimetres to centimetres wide. A plain grid misses those, so:
///   1. a square grid, fixed for the scenario, whose step keeps the phase
///      change across either array below `phase_step_rad` between
///      neighbours; S is cached on it and on the boundary circle;
///   2. every zero of the jamming gain near the disk is found: grid cells
///      whose corner values of g_Je^H w_J wind around the origin, and
///      grid-local minima of |g_Je^H w_J|, each polished by Newton's method;
///      at a zero the rate is the unjammed log2(1 + S / sigma^2);
///   3. grid-local maxima, circle-local maxima and minima of |g_Je^H w_J|
///      without a zero are refined, best first, by a trust-region Newton
///      ascent on log(gamma) (analytic derivatives over open ground,
///      differences in a city: docs/model.md), which hands
///      over to a 1-D search along the circle when the maximum is on the
///      boundary; any candidate whose unjammed bound S * kappa / sigma^2
///      (kappa = `signal_margin`) cannot beat the best found is skipped.
/// See docs/model.md, "Worst case over the eve disk".

#include <array>
#include <complex>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "models/link_factor_map.hpp"
#include "models/ray_memo.hpp"
#include "models/slot_scorer.hpp"
#include "models/validation.hpp"

namespace uavsec {

struct WorstCaseOptions {
  double phase_step_rad{1.0};     ///< max array phase change between grid neighbours
  int min_points_per_radius{8};   ///< grid step <= eps / this
  int max_points_per_radius{400}; ///< larger grids are refused (std::invalid_argument), never coarsened
  int max_refinements{24};        ///< cap on local refinements per slot (cost guard)
  double signal_margin{2.0};      ///< kappa: S varies less than this factor near a candidate
  double tolerance_m{1e-6};       ///< local refinement stops below this step
  /// In a city, prove the BS's and each slot's UAV's link factors over the
  /// grid's square first (models/link_factor_map.hpp), and each difference
  /// stencil's at once where it can (Environment::LinkPowerFactorNear), so
  /// most points cast no ray. The same result either way, to the bit
  /// (false: the reference, a ray per point).
  bool link_maps{true};
  /// Over open ground: refine with analytic derivatives, the circle-basin
  /// memo and a single-precision grid (docs/model.md, "How the worst case is
  /// found"); false: differences and a double grid, as before 2026-12-23
  /// (the same result to ~1e-12 bit/s/Hz, ~1.6x the time), which the robust
  /// planner's oracle keeps so that its plan stays the same to the bit. A
  /// city always refines by differences.
  bool analytic_refinement{true};

  /// @throws std::invalid_argument naming the field.
  /// The rules, for Validate() and for a struct that nests this one.
  void Check(const FieldChecker& c) const;
  void Validate() const;
};

struct WorstCaseResult {
  double sinr{0.0};
  double rate_bps_per_hz{0.0};
  Eigen::Vector2d position_m{Eigen::Vector2d::Zero()};  ///< where the worst eve stands (z = 0)
  int evaluations{0};        ///< jamming evaluations spent
  int jamming_zeros{0};      ///< zeros of g_Je^H w_J found in or next to the disk
};

/// Reusable search. Holds a workspace, so one instance per thread: copy a
/// prototype per thread, which shares the scenario-wide grid cache (built
/// once by the constructor: every stride's lattice and circle) and gets
/// its own workspace. The SlotScorer it refers to must outlive it. Find()
/// allocates nothing after its first call.
class WorstCaseSearch {
 public:
  WorstCaseSearch(const SlotScorer& scorer, WorstCaseOptions options = {});

  WorstCaseResult Find(const SlotState& slot);

  /// Where the last Find() saw the eve rate peak, besides its answer: the
  /// jamming zeros in the disk (projected onto it when just outside), then
  /// the grid- and circle-local maxima, highest first; at most max_count.
  /// What a cutting-plane planner keeps to learn several peaks per round.
  std::vector<Eigen::Vector2d> HotSpots(int max_count) const;

  /// The finest grid step (UAV at H_J over the disk); a slot uses 1 to
  /// kMaxStride times it, in half steps.
  double grid_step_m() const { return step_m_; }

  static constexpr int kMaxStride = 4;
  static constexpr int kCellsPerStep = 2;  // the cache's resolution: half steps

  /// Cells of the grid's square for scenario `s` (the shared cache and each
  /// instance's workspace grow with it at the rates below); 0 without a
  /// disk or when the constructor would refuse the grid. For memory
  /// estimates before anything is built.
  static double GridCells(const Scenario& s, const WorstCaseOptions& options = {});
  /// Bytes per cell of the grid's square: bounds for every grid the
  /// constructor accepts. The cache holds, per stride k (2..8 cells), per
  /// lattice point (~cells / k^2, ~0.53 cells in all) its state, BS signal,
  /// sweep-cell entry and interior entry (18 B), per point evaluated (those
  /// in the ring, ~pi/4 of them) its index and coordinates in double and in
  /// float (28 B), and the boundary circles: 14.6 B per cell for the paper
  /// scenario and at most 19.7 over disks of 12 to 770 cells' radius
  /// (measured). One instance's workspace holds, per point of the finest
  /// lattice (~0.26 cells), SINR, complex gain, quadrant and |gain|^2 (33 B)
  /// and the batch outputs (24 B in a city, 12 B in float over open
  /// ground): 11.1 B per cell for the paper scenario in a city, at most 13.
  static constexpr double kCacheBytesPerCell = 21.0;  // >= 19.7 above
  static constexpr double kWorkspaceBytesPerCell = 15.0;

 private:
  struct Point {
    double x, y;
  };
  struct Candidate {
    Point p;
    double sinr;
    double signal_w;
    bool on_circle{false};  // a circle-local maximum, or a zero's projection onto the circle
    bool zero_projection{false};  // the latter
  };
  double Sinr(const SlotState& slot, Point p, WorstCaseResult& best) const;
  /// Jamming (and with gain_re/gain_im, the array gain) at n points:
  /// batched over open ground, the scalar reference in a city, where a null
  /// jam_w asks for the gains alone (no ray cast).
  void Jammings(const SlotState& slot, const double* x, const double* y, std::size_t n, double* jam_w,
                double* gain_re, double* gain_im) const;
  void Consider(Point p, double sinr, WorstCaseResult& best) const;
  /// In a city: Sinr() at the six points q of a difference stencil around
  /// `center`, the same numbers with fewer rays (see the .cpp).
  void CityStencil(const SlotState& slot, Point center, const std::array<Point, 6>& q, double* sinr,
                   WorstCaseResult& best) const;
  /// gamma_e at p with the derivatives of its log (one evaluation).
  EveSinrJet Jet(const SlotState& slot, Point p, WorstCaseResult& best) const;
  /// Local ascent from `start`; `on_circle`: start is a point of the
  /// boundary circle; `claimant` > 0: the ascent's id in the circle-basin
  /// memo (circle_basin_owner_), 0: no memo. (Not const: it claims basins.)
  void Refine(const SlotState& slot, Point start, double step_m, bool on_circle, int claimant, WorstCaseResult& best);
  /// The basin of the circle samples (circle_sinr_) that holds the boundary
  /// point at this angle: the index of its sample-local maximum.
  int CircleBasin(double angle_rad) const;
  /// Over open ground with analytic_refinement (else RefineByDifferences).
  bool Analytic() const { return options_.analytic_refinement && scorer_.environment() == nullptr; }
  /// Refine in a city: derivatives by differences (see the .cpp).
  void RefineByDifferences(const SlotState& slot, Point start, double step_m, WorstCaseResult& best) const;
  bool NewtonZero(const SlotState& slot, Point start, double limit_m, Point& zero, WorstCaseResult& best) const;
  /// `fast`: |p - centre| without std::hypot (the open-ground refinement's).
  Point ProjectToDisk(Point p, bool fast = false) const;
  Point GridPoint(int i, int j) const;  // grid indices (i, j) in [0, side_)
  /// Grid step the phase rule allows with the UAV `uav_distance_m` from the disk.
  double GridStep(double uav_distance_m) const;
  static double GridStepFor(const Scenario& s, const WorstCaseOptions& options, double uav_distance_m);
  static int HalfCells(double radius_m, double cell_m);

  const SlotScorer& scorer_;
  WorstCaseOptions options_;
  Eigen::Vector2d center_;
  double radius_m_;
  double step_m_{0.0};   // finest grid step
  double cell_m_{0.0};   // cache resolution, step_m_ / kCellsPerStep
  int half_{0};   // grid indices run over [-half_, half_]^2
  int side_{0};   // 2 * half_ + 1
  // The lattice of one stride k (2..8 cells) on the grid: its points are
  // grid indices (first + a k, first + b k), 0 <= a, b < n, stored
  // compactly (index a n + b), so that a slot's sweep reads neighbours
  // +-1 and +-n of small arrays. Fixed per scenario.
  struct Lattice {
    int stride{0};
    int first{0};  // half_ % stride: the lattice holds the disk's centre
    int n{0};      // points per side
    std::vector<char> state;        // n * n; 0 unused, 1 in the disk, 2 the ring
    std::vector<double> signal_w;   // n * n: the BS signal (0 where unused)
    std::vector<int> inside;        // compact indices of the points evaluated (state 1 or 2)
    std::vector<double> x, y;       // their coordinates, for the batched jamming
    std::vector<float> xf, yf;      // the same relative to the disk's centre, for the single-precision batch
    std::vector<int> cells;         // lower-left corners of the cells whose corners are all evaluated
    std::vector<char> cell_has_neighbours;  // per cell: its corner has all 8 lattice neighbours
    std::vector<int> interior;      // points in the disk with all 8 lattice neighbours
    // The boundary circle at the stride's spacing: points and BS signal.
    std::vector<double> circle_x, circle_y, circle_signal_w;
  };
  // Fixed per scenario and shared by copies: one lattice per stride.
  struct Cache {
    std::vector<Lattice> lattices;  // stride kCellsPerStep + t at index t
    std::optional<LinkFactorMap> bs_links;  // in a city: the BS's link factors over the grid's square
  };
  /// In a city, the half-width of the link maps over the grid's square (the
  /// BS's once, the UAV's every slot) and their cells, `cells` per side.
  double LinkMapHalfWidth_m() const;
  double LinkMapCell_m(int cells) const;
  static constexpr int kBsLinkMapCells = 64;
  static constexpr int kUavLinkMapCells = 16;
  /// The lattice of stride k with its circle, the BS signal cast from `bs_links`.
  Lattice MakeLattice(int k, const LinkFactorMap* bs_links) const;
  std::shared_ptr<const Cache> cache_;
  const LinkFactorMap* bs_links_{nullptr};  // cache_'s, or null over open ground
  // In a city: this slot's UAV link factors (rebuilt by Find, storage kept),
  // and null over open ground.
  // (a flag, not a pointer, so that a copied search never reads another's).
  LinkFactorMap uav_links_;
  bool uav_mapped_{false};
  const LinkFactorMap* UavLinks() const { return uav_mapped_ ? &uav_links_ : nullptr; }
  // The last rays' factors (ray_memo.hpp), per node for fewer collisions:
  // an instance's own, as its workspace.
  mutable RayMemo bs_memo_, uav_memo_;
  /// The factor of the link from `node` to (x, y, 0): the map's, else the
  /// memo's or the ray's (Environment::LinkPowerFactor's value, always).
  double LinkFactor(const Eigen::Vector3d& node, const LinkFactorMap* map, RayMemo& memo, double x_m,
                    double y_m) const;
  // Workspace reused across slots, indexed like the slot's lattice (only
  // its points with state != 0 are written and read).
  std::vector<double> sinr_;
  std::vector<std::complex<double>> gain_;
  std::vector<char> quadrant_;    // quadrant of gain_, for the winding number
  std::vector<double> gain_sq_;   // |gain_|^2
  std::vector<double> circle_sinr_;
  // Per circle sample basin: the refinement that climbed it (0: none yet),
  // reset for each slot's candidate refinements.
  std::vector<int> circle_basin_owner_;
  std::vector<double> jam_w_, gain_re_, gain_im_;  // batch outputs (over open ground, the circle's)
  std::vector<float> jam_f_, gain_re_f_, gain_im_f_;  // over open ground, the grid's batch outputs
  std::vector<float> beam_f_;                        // and the beam, in single precision
  std::vector<Candidate> candidates_;
  std::vector<Point> zeros_;
};

}  // namespace uavsec
