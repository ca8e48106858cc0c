// Over 500 lines: one search (grid sweep, zeros, refinement, boundary) whose
// stages share one workspace and its invariants; split, they would not read alone.
#include "models/worst_case.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>

#include "models/eve_batch.hpp"
#include "models/line_maximum.hpp"
#include "models/rates.hpp"

namespace uavsec {
namespace {

constexpr double kPi = std::numbers::pi;

// |(dx, dy)| of a step or gradient in the open-ground refinement, where
// std::hypot's care for overflow buys nothing and costs ~5 % of a search.
// (The city's path keeps std::hypot: its results are kept to the bit.)
double Norm2(double dx, double dy) { return std::sqrt(dx * dx + dy * dy); }

// One step of the refinements' trust-region Newton on a 2-D quadratic
// model (gradient g, Hessian H): the Newton step where the model is
// concave, else the gradient to the trust radius; clipped to the radius.
// False when no step is possible (a zero gradient, a non-finite step).
// `norm`: the length function (Norm2, or std::hypot where results are kept
// to the bit).
struct TrustStep {
  double sx, sy, len;
  bool newton;
};
template <class Norm>
bool MakeTrustStep(double gx, double gy, double hxx, double hxy, double hyy, double trust, Norm norm,
                   TrustStep& step) {
  const double det = hxx * hyy - hxy * hxy;
  step.newton = false;
  if (hxx < 0 && det > 0) {  // concave model: Newton step
    step.sx = -(hyy * gx - hxy * gy) / det;
    step.sy = -(-hxy * gx + hxx * gy) / det;
    step.newton = true;
  } else {  // otherwise climb the gradient to the trust radius
    const double g = norm(gx, gy);
    if (!(g > 0)) return false;
    step.sx = gx / g * trust;
    step.sy = gy / g * trust;
  }
  step.len = norm(step.sx, step.sy);
  if (!(step.len > 0) || !std::isfinite(step.len)) return false;
  if (step.len > trust) {
    step.sx *= trust / step.len;
    step.sy *= trust / step.len;
  }
  return true;
}

// Quadrant 0..3 of z (counter-clockwise from the positive real axis).
int Quadrant(std::complex<double> z) {
  if (z.real() > 0) return z.imag() >= 0 ? 0 : 3;
  if (z.real() < 0) return z.imag() > 0 ? 1 : 2;
  return z.imag() > 0 ? 1 : 3;
}

// Quarter turns from a to b (-2..2): the quadrant method of the winding
// number, no atan2. Opposite quadrants are resolved by the cross product.
// Without branches: the sweep's cells wind in no predictable pattern.
int QuarterTurns(std::complex<double> a, int qa, std::complex<double> b, int qb) {
  static constexpr int kTurns[4] = {0, 1, 0, -1};  // by (qb - qa) mod 4; 2 is resolved below
  const int d = (qb - qa) & 3;
  const bool ccw = a.real() * b.imag() - a.imag() * b.real() > 0;
  return kTurns[d] + (d == 2) * (ccw ? 2 : -2);
}

// By the set of quadrants (a bit each) the four corners of a cell are in:
// whether its quarter turns can sum to anything but 0. Corners in one
// quadrant or two adjacent ones make steps of 0 and +-1 only, between the
// same two quadrants, which cancel around the closed cell.
constexpr std::array<bool, 16> kMayWind = [] {
  std::array<bool, 16> t{};
  for (int m = 0; m < 16; ++m) t[m] = std::popcount(static_cast<unsigned>(m)) > 2 || m == 0b0101 || m == 0b1010;
  return t;
}();

}  // namespace

void WorstCaseOptions::Check(const FieldChecker& c) const {
  c.Positive("phase_step_rad", phase_step_rad);
  c.AtLeast("min_points_per_radius", min_points_per_radius, 1);
  c.AtLeast("max_points_per_radius", max_points_per_radius, min_points_per_radius);
  c.AtLeast("max_refinements", max_refinements, 1);
  c.Finite("signal_margin", signal_margin) &&
      c.Require(signal_margin >= 1.0, "signal_margin", FieldChecker::Format(signal_margin), "must be >= 1");
  c.Positive("tolerance_m", tolerance_m);
}

void WorstCaseOptions::Validate() const { ValidateByCheck("WorstCaseOptions", *this); }

WorstCaseSearch::WorstCaseSearch(const SlotScorer& scorer, WorstCaseOptions options)
    : scorer_(scorer),
      options_((options.Validate(), options)),
      center_(scorer.scenario().eve.nominal_position_m.head<2>()),
      radius_m_(scorer.scenario().eve.radius_m) {
  if (radius_m_ == 0.0) return;
  const Scenario& s = scorer.scenario();
  // Grid step from the fastest phase variation of either array: an element
  // (a, b) changes phase by pi (a du_x + b du_y) and |du| <= |dq| / distance.
  // The UAV is never closer to the ground than H_J (plans keep z = H_J), and
  // the BS never closer to the disk than d_min below; both hold in every slot,
  // so one grid serves the whole mission and S can be cached on it.
  // The cache holds the grid at half that step, so that a slot whose UAV is
  // farther away can use any stride of 2..8 cells (1, 1.5, ..., 4 steps).
  step_m_ = GridStep(s.mission.altitude_m);
  // Never coarsen the grid below the phase rule to save time: a coarser grid
  // silently misses peaks. Refuse instead, so the caller can fall back to
  // the bound alone (uavsec eval --bound-only).
  if (radius_m_ / step_m_ > options_.max_points_per_radius) {
    throw std::invalid_argument(
        "worst case over the eve disk: eve.radius_m = " + FieldChecker::Format(radius_m_) + " m needs a grid step of " +
        FieldChecker::Format(step_m_) + " m, i.e. " + std::to_string(static_cast<long>(radius_m_ / step_m_)) +
        " points per radius, more than WorstCaseOptions::max_points_per_radius = " +
        std::to_string(options_.max_points_per_radius) + " (use the bound only: uavsec eval --bound-only)");
  }
  cell_m_ = step_m_ / kCellsPerStep;
  half_ = HalfCells(radius_m_, cell_m_);
  side_ = 2 * half_ + 1;
  auto cache = std::make_shared<Cache>();
  // (A BS on the ground keeps its rays: a map needs its node above it.)
  if (const Environment* env = scorer.environment();
      env != nullptr && options_.link_maps && s.base_station.position_m.z() > 0.0) {
    cache->bs_links.emplace(*env, s.base_station.position_m, center_, LinkMapHalfWidth_m(),
                            LinkMapCell_m(kBsLinkMapCells), LinkFactorMap::Near::kEager);
  }
  const LinkFactorMap* bs_links = cache->bs_links ? &*cache->bs_links : nullptr;
  // Every stride's lattice now, so that no copy of the search (one per
  // thread, one per evaluation) builds one again.
  for (int k = kCellsPerStep; k <= kCellsPerStep * kMaxStride; ++k) cache->lattices.push_back(MakeLattice(k, bs_links));
  cache_ = std::move(cache);
  bs_links_ = cache_->bs_links ? &*cache_->bs_links : nullptr;
}

double WorstCaseSearch::LinkFactor(const Eigen::Vector3d& node, const LinkFactorMap* map, RayMemo& memo, double x_m,
                                   double y_m) const {
  const Environment& env = *scorer_.environment();
  if (options_.link_maps) return memo.Factor(env, map, node, x_m, y_m);  // (the reference casts every ray)
  return LinkFactorMap::Serves(map, node) ? map->Factor(env, x_m, y_m)
                                          : env.LinkPowerFactor(node, Eigen::Vector3d(x_m, y_m, 0.0));
}

double WorstCaseSearch::GridStep(double uav_distance_m) const {
  return GridStepFor(scorer_.scenario(), options_, uav_distance_m);
}

double WorstCaseSearch::GridStepFor(const Scenario& s, const WorstCaseOptions& options, double uav_distance_m) {
  const Eigen::Vector2d center = s.eve.nominal_position_m.head<2>();
  const double radius_m = s.eve.radius_m;
  const Eigen::Vector3d& q_B = s.base_station.position_m;
  const double d_bs = std::hypot(q_B.z(), std::max((center - q_B.head<2>()).norm() - radius_m, 0.0));
  const int span_uav = (s.jammer.nx - 1) + (s.jammer.ny - 1);
  const int span_bs = s.base_station.num_antennas - 1;
  double step = radius_m / options.min_points_per_radius;
  if (span_uav > 0) step = std::min(step, options.phase_step_rad * uav_distance_m / (kPi * span_uav));
  if (span_bs > 0) step = std::min(step, options.phase_step_rad * d_bs / (kPi * span_bs));
  return step;
}

int WorstCaseSearch::HalfCells(double radius_m, double cell_m) {
  // The square grid covers the disk plus a ring of cells, so zeros just
  // outside (which push the maximum onto the boundary) are seen too; the
  // ring is wide enough for the coarsest stride.
  return static_cast<int>(std::ceil(radius_m / cell_m)) + 2 * kCellsPerStep * kMaxStride;
}

double WorstCaseSearch::GridCells(const Scenario& s, const WorstCaseOptions& options) {
  if (s.eve.radius_m == 0.0) return 0.0;
  const double step_m = GridStepFor(s, options, s.mission.altitude_m);
  // Refused by the constructor above this; the estimate stops there too.
  if (s.eve.radius_m / step_m > options.max_points_per_radius) return 0.0;
  const double side = 2.0 * HalfCells(s.eve.radius_m, step_m / kCellsPerStep) + 1.0;
  return side * side;
}

// The grid's whole square: the BS's map (once per scenario) in 64 x 64 cells (~2.2 m for urban.yaml's disk), each
// slot's UAV map in 16 x 16 (~8.8 m). A UAV map is rebuilt every slot, and its finest cells, along the walls, cost
// most of its ~600 hull tests at 64 x 64 (0.43 ms a slot, more than the rays they save); measured on the committed
// urban plan, 16 x 16 is the fastest (docs/performance.md). The factors are the rays' at any size.
double WorstCaseSearch::LinkMapHalfWidth_m() const { return (half_ + 1) * cell_m_; }
double WorstCaseSearch::LinkMapCell_m(int cells) const { return 2.0 * LinkMapHalfWidth_m() / cells; }

WorstCaseSearch::Point WorstCaseSearch::GridPoint(int i, int j) const {
  return {center_.x() + (i - half_) * cell_m_, center_.y() + (j - half_) * cell_m_};
}

WorstCaseSearch::Lattice WorstCaseSearch::MakeLattice(int k, const LinkFactorMap* bs_links) const {
  Lattice l;
  l.stride = k;
  l.first = half_ % k;
  l.n = (side_ - 1 - l.first) / k + 1;
  l.state.assign(static_cast<std::size_t>(l.n) * l.n, 0);
  l.signal_w.assign(l.state.size(), 0.0);
  // The points within the ring around the disk (wide enough for zeros just
  // outside it at this spacing), i-major as the sweep visits them.
  const double h = k * cell_m_;
  const double ring_r = radius_m_ + 1.5 * h;
  for (int a = 0; a < l.n; ++a) {
    for (int b = 0; b < l.n; ++b) {
      const Point p = GridPoint(l.first + a * k, l.first + b * k);
      const double r = std::hypot(p.x - center_.x(), p.y - center_.y());
      if (r > ring_r) continue;
      const int c = a * l.n + b;
      l.state[c] = r <= radius_m_ ? 1 : 2;
      l.signal_w[c] = scorer_.EveSignal_w(p.x, p.y, bs_links);
      l.inside.push_back(c);
      l.x.push_back(p.x);
      l.y.push_back(p.y);
      l.xf.push_back(static_cast<float>(p.x - center_.x()));
      l.yf.push_back(static_cast<float>(p.y - center_.y()));
    }
  }
  // The sweep's cells (all four corners used), with whether their corner
  // can be a lattice-local minimum, and the points that can be local maxima
  // (in the disk, off the lattice's edge), both in the sweep's order.
  for (int a = 0; a + 1 < l.n; ++a) {
    for (int b = 0; b + 1 < l.n; ++b) {
      const int c = a * l.n + b;
      if (!l.state[c] || !l.state[c + l.n] || !l.state[c + l.n + 1] || !l.state[c + 1]) continue;
      l.cells.push_back(c);
      l.cell_has_neighbours.push_back(a >= 1 && b >= 1);
    }
  }
  for (int a = 1; a + 1 < l.n; ++a) {
    for (int b = 1; b + 1 < l.n; ++b) {
      if (l.state[a * l.n + b] == 1) l.interior.push_back(a * l.n + b);
    }
  }
  const int circle_n = std::max(16, static_cast<int>(std::ceil(2.0 * kPi * radius_m_ / h)));
  for (int i = 0; i < circle_n; ++i) {
    const double angle = 2.0 * kPi * i / circle_n;
    l.circle_x.push_back(center_.x() + radius_m_ * std::cos(angle));
    l.circle_y.push_back(center_.y() + radius_m_ * std::sin(angle));
    l.circle_signal_w.push_back(scorer_.EveSignal_w(l.circle_x.back(), l.circle_y.back(), bs_links));
  }
  // No spare capacity from push_back's growth (kCacheBytesPerCell counts sizes).
  for (auto* v : {&l.x, &l.y, &l.circle_x, &l.circle_y, &l.circle_signal_w}) v->shrink_to_fit();
  l.xf.shrink_to_fit();
  l.yf.shrink_to_fit();
  l.inside.shrink_to_fit();
  l.cells.shrink_to_fit();
  l.cell_has_neighbours.shrink_to_fit();
  l.interior.shrink_to_fit();
  return l;
}

WorstCaseSearch::Point WorstCaseSearch::ProjectToDisk(Point p, bool fast) const {
  const double dx = p.x - center_.x(), dy = p.y - center_.y();
  const double r = fast ? Norm2(dx, dy) : std::hypot(dx, dy);
  if (r <= radius_m_) return p;
  return {center_.x() + dx * radius_m_ / r, center_.y() + dy * radius_m_ / r};
}

void WorstCaseSearch::Consider(Point p, double sinr, WorstCaseResult& best) const {
  if (sinr > best.sinr) {
    best.sinr = sinr;
    best.position_m = {p.x, p.y};
  }
}

void WorstCaseSearch::Jammings(const SlotState& slot, const double* x, const double* y, std::size_t n, double* jam_w,
                               double* gain_re, double* gain_im) const {
  if (scorer_.environment() == nullptr) {
    JammingBatch(scorer_, slot, x, y, n, jam_w, gain_re, gain_im);
    return;
  }
  // In a city the rays cost ~100 x the arithmetic, and the search's path
  // there is chaotic in the last bits (piecewise constant factors, pruning
  // across faces: docs/model.md), so it stays on the scalar reference,
  // which is the same on every CPU, whatever its SIMD units.
  for (std::size_t i = 0; i < n; ++i) {
    if (jam_w == nullptr) {  // the gain alone: no ray to cast
      const std::complex<double> g = scorer_.JammingArrayGain(slot, x[i], y[i]);
      gain_re[i] = g.real();
      gain_im[i] = g.imag();
      continue;
    }
    const Jamming j = scorer_.JammingAt(slot, x[i], y[i], UavLinks());
    jam_w[i] = j.power_w;
    if (gain_re != nullptr) {
      gain_re[i] = j.array_gain.real();
      gain_im[i] = j.array_gain.imag();
    }
  }
}

double WorstCaseSearch::Sinr(const SlotState& slot, Point p, WorstCaseResult& best) const {
  // One point (a zero's peak, a step of the refinement by differences).
  // Over open ground through the batched kernels, as the grid's double
  // batch: a point's value is the same alone or in a batch (eve_batch.hpp).
  ++best.evaluations;
  if (scorer_.environment() == nullptr) {
    double signal_w, jam_w;
    EveSignalsBatch(scorer_, &p.x, &p.y, 1, &signal_w);
    JammingBatch(scorer_, slot, &p.x, &p.y, 1, &jam_w, nullptr, nullptr);
    return scorer_.EveSinrFrom(signal_w, jam_w);
  }
  // EveSignal_w and JammingAt, with the memo's factors: the same numbers.
  const double signal_w = scorer_.EveSignalLineOfSight_w(p.x, p.y) *
                          LinkFactor(scorer_.scenario().base_station.position_m, bs_links_, bs_memo_, p.x, p.y);
  const double jam_w =
      scorer_.JammingLineOfSight(slot, p.x, p.y).power_w * LinkFactor(slot.q_J_m, UavLinks(), uav_memo_, p.x, p.y);
  return scorer_.EveSinrFrom(signal_w, jam_w);
}

void WorstCaseSearch::CityStencil(const SlotState& slot, Point center, const std::array<Point, 6>& q, double* sinr,
                                  WorstCaseResult& best) const {
  // Exactly Sinr() at each point, with fewer rays: a stencil is ~1e-3 of
  // the trust radius across, so away from a shadow's edge one test of all
  // the links into its square (Environment::LinkPowerFactorNear) gives
  // each node's factor for all six points; where it cannot, each point
  // casts its own ray, as before.
  const Environment& env = *scorer_.environment();
  const Eigen::Vector3d& q_B = scorer_.scenario().base_station.position_m;
  const Eigen::Vector3d c(center.x, center.y, 0.0);
  double radius_m = 0.0;
  for (const Point& x : q) radius_m = std::max({radius_m, std::abs(x.x - center.x), std::abs(x.y - center.y)});
  struct Near {
    int state{0};  // 0 not yet tested, 1 proven (factor), -1 not
    double factor{1.0};
  };
  auto factor = [&](const Eigen::Vector3d& node, const LinkFactorMap* map, Near& near, RayMemo& memo,
                    const Point& x) {
    const bool mapped = LinkFactorMap::Serves(map, node);
    double f;
    if (mapped && map->Lookup(x.x, x.y, f)) return f;
    if (near.state == 0) {
      // Over the map cell's near columns when the whole square is in one.
      std::span<const std::uint32_t> columns;
      const bool listed = mapped && map->NearColumnsOf(env, center.x, center.y, radius_m, columns);
      near.state = env.LinkPowerFactorNear(node, c, radius_m, near.factor, listed ? &columns : nullptr) ? 1 : -1;
    }
    if (near.state > 0) return near.factor;
    return LinkFactor(node, map, memo, x.x, x.y);
  };
  Near bs, uav;
  if (!options_.link_maps) bs.state = uav.state = -1;  // the reference: a ray per point
  for (int i = 0; i < 6; ++i) {
    ++best.evaluations;
    const double signal_w =
        scorer_.EveSignalLineOfSight_w(q[i].x, q[i].y) * factor(q_B, bs_links_, bs, bs_memo_, q[i]);
    const double jam_w = scorer_.JammingLineOfSight(slot, q[i].x, q[i].y).power_w *
                         factor(slot.q_J_m, UavLinks(), uav, uav_memo_, q[i]);
    sinr[i] = scorer_.EveSinrFrom(signal_w, jam_w);
  }
}

EveSinrJet WorstCaseSearch::Jet(const SlotState& slot, Point p, WorstCaseResult& best) const {
  ++best.evaluations;
  return scorer_.EveSinrWithDerivatives(slot, p.x, p.y, bs_links_, UavLinks());
}

int WorstCaseSearch::CircleBasin(double angle_rad) const {
  // The samples are at angles 2 pi i / n (MakeLattice); from the two around
  // the angle, uphill to a sample-local maximum (>= both neighbours, as the
  // candidates are chosen).
  const int n = static_cast<int>(circle_sinr_.size());
  const double* v = circle_sinr_.data();
  const double turns = angle_rad / (2.0 * kPi);
  int i = static_cast<int>(std::floor((turns - std::floor(turns)) * n)) % n;
  const int next = (i + 1) % n;
  if (v[next] > v[i]) i = next;
  for (int steps = 0; steps < n; ++steps) {
    const int left = (i + n - 1) % n, right = (i + 1) % n;
    if (v[i] >= v[left] && v[i] >= v[right]) break;
    i = v[left] > v[right] ? left : right;
  }
  return i;
}

void WorstCaseSearch::Refine(const SlotState& slot, Point start, double step_m, bool on_circle, int claimant,
                             WorstCaseResult& best) {
  if (!Analytic()) {
    RefineByDifferences(slot, start, step_m, best);
    return;
  }
  // Interior: a trust-region Newton ascent on log(gamma) with its analytic
  // gradient and Hessian (SlotScorer::EveSinrWithDerivatives: one point per
  // step, where finite differences took a six-point stencil); it follows
  // the elongated ridges near jamming minima that a compass search crawls
  // along. Once a step would leave the disk the maximum is on the boundary,
  // where a 1-D search in the angle takes over (and hands back to the
  // interior if stepping inward gains).
  Point p = ProjectToDisk(start, true);
  EveSinrJet at = Jet(slot, p, best);
  double trust = step_m;
  const double tol = options_.tolerance_m;
  // A start on the circle whose gradient points out of the disk begins on
  // the boundary (the interior step would only be projected back onto it).
  const double out_x = (p.x - center_.x()) / radius_m_, out_y = (p.y - center_.y()) / radius_m_;
  bool on_boundary = on_circle && at.grad_x * out_x + at.grad_y * out_y > 0.0;
  for (int phase = 0; phase < 4; ++phase) {
    bool hit_boundary = on_boundary;
    on_boundary = false;
    for (int it = 0; it < 100 && trust >= tol && !hit_boundary; ++it) {
      const double gx = at.grad_x, gy = at.grad_y, hxx = at.hess_xx, hxy = at.hess_xy, hyy = at.hess_yy;
      TrustStep step;
      if (!MakeTrustStep(gx, gy, hxx, hxy, hyy, trust, Norm2, step)) break;
      const double sx = step.sx, sy = step.sy, len = step.len;
      const bool newton = step.newton;
      // The model is exact to second order, so a full Newton step predicted
      // to gain < 1e-12 in log(gamma) is not worth its evaluation.
      if (newton && len <= trust && 0.5 * (gx * sx + gy * sy) < 1e-12) break;
      const Point raw{p.x + sx, p.y + sy};
      const Point q = ProjectToDisk(raw, true);
      const EveSinrJet trial = Jet(slot, q, best);
      if (trial.log_sinr > at.log_sinr) {
        const bool outside = q.x != raw.x || q.y != raw.y;
        p = q;
        at = trial;
        if (outside) {
          hit_boundary = true;
          break;
        }
        // Converged: the step is tiny, or a full Newton step was predicted
        // to gain < 1e-10 in log(gamma) (< 2e-10 bit/s/Hz) and did.
        if (std::min(len, trust) < tol || (newton && len <= trust && 0.5 * (gx * sx + gy * sy) < 1e-10)) break;
        trust = std::max(trust, 2 * std::min(len, trust));
      } else {
        trust = 0.25 * std::min(len, trust);
      }
    }
    if (!hit_boundary) break;
    // Along the boundary circle, in arc length t = eps * angle: the same
    // trust-region Newton in one dimension. With the tangent T and the
    // outward normal N at the point, f'(t) = grad . T and
    // f''(t) = T^T H T - grad . N / eps (the circle's curvature).
    auto circle_point = [&](double t) {
      double sin_a, cos_a;
      ::sincos(t / radius_m_, &sin_a, &cos_a);
      return Point{center_.x() + radius_m_ * cos_a, center_.y() + radius_m_ * sin_a};
    };
    double arc = radius_m_ * std::atan2(p.y - center_.y(), p.x - center_.x());
    // An ascent along the circle from here ends at the peak of the circle
    // samples' basin it is in (between two sample-local minima); once one
    // ascent has climbed a basin, another that enters it follows the same
    // way to the same peak, already considered: stop, keeping what this one
    // reached. (An ascent that comes back to a basin it claimed itself goes
    // on: it is higher there than the peak it found, so the basin is not
    // one peak's.)
    if (claimant != 0) {
      int& owner = circle_basin_owner_[CircleBasin(arc / radius_m_)];
      if (owner != 0 && owner != claimant) {
        Consider(p, at.sinr, best);
        return;
      }
      owner = claimant;
    }
    double arc_trust = std::max(trust, 10 * tol);
    for (int it = 0; it < 100 && arc_trust >= tol; ++it) {
      const double nx = (p.x - center_.x()) / radius_m_, ny = (p.y - center_.y()) / radius_m_;
      const double tx = -ny, ty = nx;
      const double g = at.grad_x * tx + at.grad_y * ty;
      const double curv = at.hess_xx * tx * tx + 2.0 * at.hess_xy * tx * ty + at.hess_yy * ty * ty -
                          (at.grad_x * nx + at.grad_y * ny) / radius_m_;
      const bool newton = curv < 0;
      double step = newton ? -g / curv : (g > 0 ? arc_trust : -arc_trust);
      if (!std::isfinite(step) || step == 0) break;
      step = std::clamp(step, -arc_trust, arc_trust);
      if (newton && std::abs(step) < arc_trust && 0.5 * g * step < 1e-12) break;  // as in the interior
      const Point q = circle_point(arc + step);
      const EveSinrJet trial = Jet(slot, q, best);
      if (trial.log_sinr > at.log_sinr) {
        arc += step;
        p = q;
        at = trial;
        if (std::abs(step) < tol || (newton && 0.5 * g * step < 1e-10)) break;
        arc_trust = std::max(arc_trust, 2 * std::abs(step));
      } else {
        arc_trust = 0.25 * std::abs(step);
      }
    }
    // A boundary maximum is one only if stepping inward does not help: by
    // the model, the step e inward changes log(gamma) by
    // -e grad . N + e^2 / 2 N^T H N, and only a predicted gain is tried.
    const double inward = std::max(10 * tol, 1e-3 * step_m);
    {
      const double nx = (p.x - center_.x()) / radius_m_, ny = (p.y - center_.y()) / radius_m_;
      const double slope = at.grad_x * nx + at.grad_y * ny;
      const double curv = at.hess_xx * nx * nx + 2.0 * at.hess_xy * nx * ny + at.hess_yy * ny * ny;
      if (-inward * slope + 0.5 * inward * inward * curv <= 0.0) break;
    }
    const Point in{p.x + (center_.x() - p.x) * inward / radius_m_, p.y + (center_.y() - p.y) * inward / radius_m_};
    const EveSinrJet inner = Jet(slot, in, best);
    if (!(inner.log_sinr > at.log_sinr)) break;
    p = in;
    at = inner;
    trust = inward;
  }
  Consider(p, at.sinr, best);
}

void WorstCaseSearch::RefineByDifferences(const SlotState& slot, Point start, double step_m,
                                          WorstCaseResult& best) const {
  // The city's refinement (and open ground's without analytic_refinement):
  // the same trust-region Newton as Refine, with derivatives by central
  // differences of log(gamma) (a six-point stencil per step, one point per
  // trial). The link factors are piecewise constant, and only differences
  // see a wall's step, which is where the worst eve of a city slot stands
  // (docs/model.md); analytic derivatives and the circle-basin memo lose
  // peaks there (measured: up to 0.48 bit/s/Hz on a committed urban plan's
  // slot), so the city keeps this.
  const bool city = scorer_.environment() != nullptr;
  auto log_sinr = [&](Point q) { return std::log(Sinr(slot, q, best) + 1e-300); };
  // The stencil: over open ground in one batch (the same values as one by one).
  auto log_stencil = [&](Point center, const std::array<Point, 6>& q, double* f) {
    if (city) {
      double sinr[6];
      CityStencil(slot, center, q, sinr, best);
      for (int i = 0; i < 6; ++i) f[i] = std::log(sinr[i] + 1e-300);
      return;
    }
    double x[6], y[6], signal_w[6], jam_w[6];
    for (int i = 0; i < 6; ++i) {
      x[i] = q[i].x;
      y[i] = q[i].y;
    }
    EveSignalsBatch(scorer_, x, y, 6, signal_w);
    JammingBatch(scorer_, slot, x, y, 6, jam_w, nullptr, nullptr);
    for (int i = 0; i < 6; ++i) f[i] = std::log(scorer_.EveSinrFrom(signal_w[i], jam_w[i]) + 1e-300);
    best.evaluations += 6;
  };
  Point p = ProjectToDisk(start);
  double value = log_sinr(p);
  double trust = step_m;
  const double tol = options_.tolerance_m;
  double f[6] = {};  // the last stencil's values, at (stencil_x, stencil_y) with step stencil_h
  double stencil_x = std::numeric_limits<double>::quiet_NaN(), stencil_y = stencil_x, stencil_h = stencil_x;
  for (int phase = 0; phase < 4; ++phase) {
    bool hit_boundary = false;
    for (int it = 0; it < 100 && trust >= tol; ++it) {
      // Difference step well below the trust radius: at a needle peak the
      // curvature changes on the scale of the peak itself.
      double h = std::max(0.1 * tol, 1e-3 * trust);
      // A rejected trial leaves p as it was. In a city the stencil stays
      // too, as a trust-region method keeps its model and shrinks only its
      // radius: there most rejections are a wall's step in the trial's way,
      // which a smaller stencil does not see better (29 % fewer stencils on
      // the committed urban proposed plan; docs/performance.md). After five
      // rejections in a row the kept h (1e-3 of the radius it was made at)
      // reaches the radius: the differences then span the trust region, a
      // coarser model of the function there, not a wrong one. Over open
      // ground the stencil shrinks with the radius, as before: the robust
      // planner's oracle takes this path, and its cutting planes follow the
      // last digits of every worst case (docs/performance.md, "The robust
      // planner"). Either way, once the trust radius is below 100 tol h
      // stops shrinking: the same stencil again, whose values are the last
      // ones.
      if (city && p.x == stencil_x && p.y == stencil_y) h = stencil_h;
      if (!(p.x == stencil_x && p.y == stencil_y && h == stencil_h)) {
        log_stencil(p,
                    {Point{p.x + h, p.y}, Point{p.x - h, p.y}, Point{p.x, p.y + h}, Point{p.x, p.y - h},
                     Point{p.x + h, p.y + h}, Point{p.x - h, p.y - h}},
                    f);
        stencil_x = p.x;
        stencil_y = p.y;
        stencil_h = h;
      }
      const double fxp = f[0], fxm = f[1], fyp = f[2], fym = f[3], fpp = f[4], fmm = f[5];
      const double gx = (fxp - fxm) / (2 * h), gy = (fyp - fym) / (2 * h);
      const double hxx = (fxp - 2 * value + fxm) / (h * h), hyy = (fyp - 2 * value + fym) / (h * h);
      const double hxy = (fpp + fmm - fxp - fxm - fyp - fym + 2 * value) / (2 * h * h);
      TrustStep step;
      if (!MakeTrustStep(gx, gy, hxx, hxy, hyy, trust, [](double a, double b) { return std::hypot(a, b); }, step)) break;
      const double sx = step.sx, sy = step.sy, len = step.len;
      const bool newton = step.newton;
      const Point raw{p.x + sx, p.y + sy};
      const Point q = ProjectToDisk(raw);
      const double v = log_sinr(q);
      if (v > value) {
        const bool outside = q.x != raw.x || q.y != raw.y;
        p = q;
        value = v;
        if (outside) {
          hit_boundary = true;
          break;
        }
        if (std::min(len, trust) < tol || (newton && len <= trust && 0.5 * (gx * sx + gy * sy) < 1e-10)) break;
        trust = std::max(trust, 2 * std::min(len, trust));
      } else {
        trust = 0.25 * std::min(len, trust);
      }
    }
    if (!hit_boundary) break;
    // Along the boundary circle, in arc length t = eps * angle.
    auto circle_point = [&](double t) {
      const double a = t / radius_m_;
      return Point{center_.x() + radius_m_ * std::cos(a), center_.y() + radius_m_ * std::sin(a)};
    };
    double arc = radius_m_ * std::atan2(p.y - center_.y(), p.x - center_.x());
    double arc_trust = std::max(trust, 10 * tol);
    if (city) {
      // Uphill by the central differences, then by values alone
      // (MaximizeAlongRay: doubling steps, then Brent's method): one value
      // per step where open ground's Newton steps take three. A city's
      // boundary maxima are mostly a wall's shadow along the circle, where
      // differences say nothing and those steps crept onto the wall in
      // factors of 4 (57 % fewer values along the circle on the committed
      // urban proposed plan; docs/performance.md).
      const double h = std::max(0.1 * tol, 1e-3 * arc_trust);
      const double g = (log_sinr(circle_point(arc + h)) - log_sinr(circle_point(arc - h))) / (2 * h);
      if (std::isfinite(g) && g != 0) {
        const double dir = g > 0 ? 1.0 : -1.0;
        LineMaximumOptions line;
        line.max_step = kPi * radius_m_;  // half the circle either way
        line.first_step = std::min(arc_trust, line.max_step);
        line.tolerance = tol;
        const LineMaximum m =
            MaximizeAlongRay([&](double t) { return log_sinr(circle_point(arc + dir * t)); }, value, line);
        arc += dir * m.t;
        value = m.value;
      }
    }
    for (int it = 0; !city && it < 100 && arc_trust >= tol; ++it) {  // open ground
      const double h = std::max(0.1 * tol, 1e-3 * arc_trust);
      const double fp = log_sinr(circle_point(arc + h)), fm = log_sinr(circle_point(arc - h));
      const double g = (fp - fm) / (2 * h), curv = (fp - 2 * value + fm) / (h * h);
      const bool newton = curv < 0;
      double step = newton ? -g / curv : (g > 0 ? arc_trust : -arc_trust);
      if (!std::isfinite(step) || step == 0) break;
      step = std::clamp(step, -arc_trust, arc_trust);
      const double v = log_sinr(circle_point(arc + step));
      if (v > value) {
        arc += step;
        value = v;
        if (std::abs(step) < tol || (newton && 0.5 * g * step < 1e-10)) break;
        arc_trust = std::max(arc_trust, 2 * std::abs(step));
      } else {
        arc_trust = 0.25 * std::abs(step);
      }
    }
    p = circle_point(arc);
    // A boundary maximum is one only if stepping inward does not help.
    const double inward = std::max(10 * tol, 1e-3 * step_m);
    const Point in{p.x + (center_.x() - p.x) * inward / radius_m_, p.y + (center_.y() - p.y) * inward / radius_m_};
    const double v_in = log_sinr(in);
    if (!(v_in > value)) break;
    p = in;
    value = v_in;
    trust = inward;
  }
  Consider(p, std::exp(value) - 1e-300, best);
}

bool WorstCaseSearch::NewtonZero(const SlotState& slot, Point start, double limit_m, Point& zero,
                                 WorstCaseResult& best) const {
  // Solve g_Je(x, y)^H w_J = 0 (two real equations, two unknowns) by Newton
  // with a forward-difference Jacobian; the gain is smooth on the grid scale.
  Point p = start;
  const double h = 1e-6 * step_m_;
  double last_abs = std::numeric_limits<double>::infinity();
  // From a seed within a cell Newton converges in a handful of steps; no
  // progress means no zero nearby (a deep minimum), so give up early.
  for (int it = 0; it < 12; ++it) {
    best.evaluations += 3;
    // The point and its two forward neighbours in one batch.
    const double x[3] = {p.x, p.x + h, p.x}, y[3] = {p.y, p.y, p.y + h};
    double jam_w[3], re[3], im[3];
    // Gains only: in a city no ray is cast for them (the power is unused).
    Jammings(slot, x, y, 3, scorer_.environment() == nullptr ? jam_w : nullptr, re, im);
    const std::complex<double> f(re[0], im[0]);
    if (std::abs(f) >= last_abs) return false;
    last_abs = std::abs(f);
    const std::complex<double> fx = (std::complex<double>(re[1], im[1]) - f) / h;
    const std::complex<double> fy = (std::complex<double>(re[2], im[2]) - f) / h;
    const double det = fx.real() * fy.imag() - fy.real() * fx.imag();
    if (!(std::abs(det) > 0.0)) return false;
    // [fx fy] [dx dy]^T = -f in real 2x2 form (Cramer's rule).
    const double dx = (-f.real() * fy.imag() + fy.real() * f.imag()) / det;
    const double dy = (-fx.real() * f.imag() + fx.imag() * f.real()) / det;
    p = {p.x + dx, p.y + dy};
    if (std::hypot(p.x - start.x, p.y - start.y) > limit_m) return false;
    if (std::hypot(dx, dy) < 1e-10 * step_m_) {
      zero = p;
      return true;
    }
  }
  return false;
}

WorstCaseResult WorstCaseSearch::Find(const SlotState& slot) {
  WorstCaseResult best;
  if (radius_m_ == 0.0) {
    best.sinr = Sinr(slot, {center_.x(), center_.y()}, best);
    best.rate_bps_per_hz = Rate_bps_per_hz(best.sinr);
    best.position_m = center_;
    return best;
  }
  // In a city, this slot's UAV link factors over the grid's square, so that
  // most of its points cast no ray (the same factors: link_factor_map.hpp).
  uav_mapped_ = false;
  // (A UAV on or below the ground, which no valid plan has, keeps the rays.)
  if (const Environment* env = scorer_.environment();
      env != nullptr && options_.link_maps && slot.q_J_m.allFinite() && slot.q_J_m.z() > 0.0) {
    uav_links_.Rebuild(*env, slot.q_J_m, center_, LinkMapHalfWidth_m(), LinkMapCell_m(kUavLinkMapCells),
                      LinkFactorMap::Near::kLazy);
    uav_mapped_ = true;
  }
  // This slot's stride on the cached grid: as coarse as the UAV's actual
  // distance to the disk allows (the phase rule of the grid step).
  const double rho_uav = (center_ - slot.q_J_m.head<2>()).norm();
  const double d_uav = std::hypot(slot.q_J_m.z(), std::max(rho_uav - radius_m_, 0.0));
  const int k = std::clamp(static_cast<int>(GridStep(d_uav) / cell_m_), kCellsPerStep, kCellsPerStep * kMaxStride);
  const double h = k * cell_m_;
  const Lattice& lattice = cache_->lattices[k - kCellsPerStep];
  const int n = lattice.n;
  const std::vector<char>& state = lattice.state;
  const std::vector<double>& signal_w = lattice.signal_w;
  // Only the lattice's points in the ring are written and read, so the
  // workspace needs no clearing between slots. It is sized once for the
  // finest lattice, the largest (kWorkspaceBytesPerCell counts that).
  const Lattice& finest = cache_->lattices.front();
  // Over open ground the grid's batch is in single precision (it only
  // seeds the search: every value reported is recomputed in double), and
  // the double batch holds the circle alone.
  const bool single_grid = Analytic();  // the single-precision grid goes with the analytic refinement
  if (const std::size_t most = finest.state.size(); sinr_.capacity() < most) {
    const std::size_t batch =
        std::max({single_grid ? std::size_t{0} : finest.inside.size(), finest.circle_x.size(), std::size_t{1}});
    sinr_.reserve(most);
    gain_.reserve(most);
    quadrant_.reserve(most);
    gain_sq_.reserve(most);
    for (auto* v : {&jam_w_, &gain_re_, &gain_im_}) v->reserve(batch);
    if (single_grid) {
      for (auto* v : {&jam_f_, &gain_re_f_, &gain_im_f_}) v->reserve(finest.inside.size());
      beam_f_.reserve(2 * static_cast<std::size_t>(scorer_.ma_array().size()));
    }
    circle_sinr_.reserve(finest.circle_x.size());
    circle_basin_owner_.reserve(finest.circle_x.size());
  }
  const std::size_t cells = state.size();
  sinr_.resize(cells);
  gain_.resize(cells);
  quadrant_.resize(cells);
  gain_sq_.resize(cells);
  // The jamming at every point in the ring, in one batch (models/eve_batch.hpp).
  const std::size_t m = lattice.inside.size();
  const int circle_n = static_cast<int>(lattice.circle_x.size());
  jam_w_.resize(std::max<std::size_t>({single_grid ? 0 : m, static_cast<std::size_t>(circle_n), 1}));
  gain_re_.resize(jam_w_.size());
  gain_im_.resize(jam_w_.size());
  best.evaluations += static_cast<int>(m);
  // The highest grid SINR in the disk: over open ground a seed's value only
  // (single precision), never a result.
  double grid_max = 0.0;
  if (single_grid) {
    beam_f_.resize(2 * static_cast<std::size_t>(slot.w_J.size()));
    for (Eigen::Index i = 0; i < slot.w_J.size(); ++i) {
      beam_f_[2 * i] = static_cast<float>(slot.w_J[i].real());
      beam_f_[2 * i + 1] = static_cast<float>(slot.w_J[i].imag());
    }
    for (auto* v : {&jam_f_, &gain_re_f_, &gain_im_f_}) v->resize(m);
    JammingBatchF32(scorer_, slot, center_, lattice.xf.data(), lattice.yf.data(), m, beam_f_.data(), jam_f_.data(),
                    gain_re_f_.data(), gain_im_f_.data());
    for (std::size_t t = 0; t < m; ++t) {
      const int c = lattice.inside[t];
      const std::complex<double> g(gain_re_f_[t], gain_im_f_[t]);
      gain_[c] = g;
      quadrant_[c] = static_cast<char>(Quadrant(g));
      gain_sq_[c] = std::norm(g);
      sinr_[c] = scorer_.EveSinrFrom(signal_w[c], jam_f_[t]);
      if (state[c] == 1) grid_max = std::max(grid_max, sinr_[c]);
    }
  } else {
    Jammings(slot, lattice.x.data(), lattice.y.data(), m, jam_w_.data(), gain_re_.data(), gain_im_.data());
    for (std::size_t t = 0; t < m; ++t) {
      const int c = lattice.inside[t];
      const std::complex<double> g(gain_re_[t], gain_im_[t]);
      gain_[c] = g;
      quadrant_[c] = static_cast<char>(Quadrant(g));
      gain_sq_[c] = std::norm(g);
      sinr_[c] = scorer_.EveSinrFrom(signal_w[c], jam_w_[t]);
      if (state[c] == 1) Consider({lattice.x[t], lattice.y[t]}, sinr_[c], best);
    }
  }
  // The boundary circle at the same spacing (its points and BS signal are
  // the lattice's: a slot pays no BS -> eve ray or BS array sum again).
  circle_sinr_.resize(circle_n);
  Jammings(slot, lattice.circle_x.data(), lattice.circle_y.data(), circle_n, jam_w_.data(), nullptr, nullptr);
  best.evaluations += circle_n;
  for (int c = 0; c < circle_n; ++c) {
    circle_sinr_[c] = scorer_.EveSinrFrom(lattice.circle_signal_w[c], jam_w_[c]);
    Consider({lattice.circle_x[c], lattice.circle_y[c]}, circle_sinr_[c], best);
  }
  // Lattice point (a, b) is grid point (first + a k, first + b k).
  const auto lattice_point = [&](int a, int b) {
    return GridPoint(lattice.first + a * k, lattice.first + b * k);
  };

  candidates_.clear();
  zeros_.clear();
  bool best_is_zero = false;
  // Zeros of the jamming gain: needle peaks of the eve rate.
  const bool jamming = slot.beam_norm_sq > 0.0 && scorer_.scenario().jammer.power_w > 0.0;
  for (std::size_t cell = 0; jamming && cell < lattice.cells.size(); ++cell) {
    const int c00 = lattice.cells[cell], c10 = c00 + n, c11 = c10 + 1, c01 = c00 + 1;
    const int quadrants = (1 << quadrant_[c00]) | (1 << quadrant_[c10]) | (1 << quadrant_[c11]) | (1 << quadrant_[c01]);
    int quarter_turns = 0;
    if (kMayWind[quadrants]) {
      quarter_turns = QuarterTurns(gain_[c00], quadrant_[c00], gain_[c10], quadrant_[c10]) +
                      QuarterTurns(gain_[c10], quadrant_[c10], gain_[c11], quadrant_[c11]) +
                      QuarterTurns(gain_[c11], quadrant_[c11], gain_[c01], quadrant_[c01]) +
                      QuarterTurns(gain_[c01], quadrant_[c01], gain_[c00], quadrant_[c00]);
    }
    // A lattice-local minimum of |gain| also seeds Newton: two close zeros
    // of opposite orientation cancel the winding, and a deep minimum
    // without a zero is a narrow peak too.
    bool local_min = lattice.cell_has_neighbours[cell] != 0;
    const double a0 = gain_sq_[c00];
    for (int si = -1; si <= 1 && local_min; ++si) {
      for (int sj = -1; sj <= 1; ++sj) {
        const int nb = c00 + si * n + sj;
        if (nb != c00 && state[nb] && gain_sq_[nb] < a0) {
          local_min = false;
          break;
        }
      }
    }
    const bool wound = quarter_turns != 0;  // a multiple of 4: the cell holds a zero
    if (!wound && !local_min) continue;
    const Point corner = lattice_point(c00 / n, c00 % n);
    const Point seed = wound ? Point{corner.x + 0.5 * h, corner.y + 0.5 * h} : corner;
    Point zero{};
    if (!NewtonZero(slot, seed, 2.0 * h, zero, best)) {
      if (local_min && state[c00] == 1) candidates_.push_back({corner, sinr_[c00], signal_w[c00]});
      continue;
    }
    const double r = std::hypot(zero.x - center_.x(), zero.y - center_.y());
    if (r > radius_m_ + 2.0 * h) continue;
    const bool seen = std::any_of(zeros_.begin(), zeros_.end(), [&zero, this](const Point& z) {
      return std::hypot(z.x - zero.x, z.y - zero.y) < 1e-6 * step_m_;
    });
    if (seen) continue;
    zeros_.push_back(zero);
    // Inside the disk the zero is (to ~1e-9 relative) the peak itself;
    // outside, the peak on the circle is refined below from its projection.
    const Point at = ProjectToDisk(zero);
    const double v = Sinr(slot, at, best);
    if (r <= radius_m_) {
      if (v > std::max(best.sinr, grid_max)) best_is_zero = true;
      Consider(at, v, best);
    } else {
      candidates_.push_back({at, v, scorer_.EveSignal_w(at.x, at.y, bs_links_), true, true});
    }
  }
  best.jamming_zeros = static_cast<int>(zeros_.size());
  if (best_is_zero) {
    // Polish the peak at the best zero: it is millimetres across.
    Refine(slot, {best.position_m.x(), best.position_m.y()}, std::min(1e-4, 0.5 * step_m_), false, 0, best);
  }

  // Lattice- and circle-local maxima.
  for (const int c : lattice.interior) {
    bool is_max = true;
    for (int si = -1; si <= 1 && is_max; ++si) {
      for (int sj = -1; sj <= 1; ++sj) {
        const int nb = c + si * n + sj;
        if (nb != c && state[nb] == 1 && sinr_[nb] > sinr_[c]) {
          is_max = false;
          break;
        }
      }
    }
    if (is_max) candidates_.push_back({lattice_point(c / n, c % n), sinr_[c], signal_w[c]});
  }
  for (int c = 0; c < circle_n; ++c) {
    const double v = circle_sinr_[c];
    if (v >= circle_sinr_[(c + circle_n - 1) % circle_n] && v >= circle_sinr_[(c + 1) % circle_n]) {
      candidates_.push_back({{lattice.circle_x[c], lattice.circle_y[c]}, v, lattice.circle_signal_w[c], true});
    }
  }
  std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) { return a.sinr > b.sinr; });
  // The circle basins' claims, by candidate (refinement index + 1). A
  // zero's projection neither checks nor claims: its peak is a needle that
  // can share a basin with a broad one.
  circle_basin_owner_.assign(circle_n, 0);
  // No point near a candidate can beat S kappa / sigma^2 (no jamming at all),
  // so candidates whose bound is below the best found need no refinement.
  int refinements = 0;
  for (auto it = candidates_.begin(); it != candidates_.end(); ++it) {
    const Candidate& c = *it;
    if (refinements == options_.max_refinements) break;
    if (scorer_.EveSinrFrom(c.signal_w * options_.signal_margin, 0.0) <= best.sinr) continue;
    ++refinements;
    // A point that is both a lattice-local maximum of the rate and a local
    // minimum of |gain| without a zero is a candidate twice; its second
    // ascent would retrace the first (in a city 15 % of the evaluations).
    // It still counts against max_refinements, as its ascent did, so that
    // the cap binds where it did and every result stays the same.
    if (std::any_of(candidates_.begin(), it, [&c](const Candidate& d) {
          return d.p.x == c.p.x && d.p.y == c.p.y && d.on_circle == c.on_circle &&
                 d.zero_projection == c.zero_projection;
        })) {
      continue;
    }
    Refine(slot, c.p, 0.5 * h, c.on_circle, Analytic() && !c.zero_projection ? refinements : 0, best);
  }
  best.rate_bps_per_hz = Rate_bps_per_hz(best.sinr);
  return best;
}

std::vector<Eigen::Vector2d> WorstCaseSearch::HotSpots(int max_count) const {
  std::vector<Eigen::Vector2d> out;
  for (const Point& z : zeros_) {
    if (static_cast<int>(out.size()) >= max_count) return out;
    const Point p = ProjectToDisk(z);
    out.emplace_back(p.x, p.y);
  }
  for (const Candidate& c : candidates_) {
    if (static_cast<int>(out.size()) >= max_count) break;
    out.emplace_back(c.p.x, c.p.y);
  }
  return out;
}

}  // namespace uavsec
