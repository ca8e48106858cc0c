#include "sim/worst_case.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "models/rates.hpp"

namespace uavsec {
namespace {

constexpr double kPi = std::numbers::pi;

// Phase of b relative to a, in (-pi, pi].
double PhaseStep(std::complex<double> a, std::complex<double> b) { return std::arg(b * std::conj(a)); }

}  // namespace

void WorstCaseOptions::Validate() const {
  std::vector<FieldIssue> issues;
  const FieldChecker c(&issues, "");
  c.Positive("phase_step_rad", phase_step_rad);
  c.AtLeast("min_points_per_radius", min_points_per_radius, 1);
  c.AtLeast("max_points_per_radius", max_points_per_radius, min_points_per_radius);
  c.AtLeast("refine_count", refine_count, 1);
  c.Positive("tolerance_m", tolerance_m);
  ThrowIfIssues("WorstCaseOptions", issues);
}

WorstCaseSearch::WorstCaseSearch(const SlotScorer& scorer, WorstCaseOptions options)
    : scorer_(scorer),
      options_((options.Validate(), options)),
      center_(scorer.scenario().eve.nominal_position_m.head<2>()),
      radius_m_(scorer.scenario().eve.radius_m) {}

WorstCaseSearch::Point WorstCaseSearch::ProjectToDisk(Point p) const {
  const double dx = p.x - center_.x(), dy = p.y - center_.y();
  const double r = std::hypot(dx, dy);
  if (r <= radius_m_) return p;
  return {center_.x() + dx * radius_m_ / r, center_.y() + dy * radius_m_ / r};
}

void WorstCaseSearch::Refine(const SlotState& slot, Point start, double step_m, WorstCaseResult& best) {
  // Projected compass search over 8 directions. Robust on the boundary,
  // where the maximum often lies, and needs no derivatives.
  static constexpr double kDirs[8][2] = {{1, 0},  {-1, 0}, {0, 1},  {0, -1},
                                         {0.70710678118654752, 0.70710678118654752},
                                         {-0.70710678118654752, 0.70710678118654752},
                                         {0.70710678118654752, -0.70710678118654752},
                                         {-0.70710678118654752, -0.70710678118654752}};
  Point p = ProjectToDisk(start);
  double value = scorer_.EveSinr(slot, p.x, p.y);
  ++best.evaluations;
  while (step_m >= options_.tolerance_m) {
    Point best_p = p;
    double best_v = value;
    for (const auto& d : kDirs) {
      const Point q = ProjectToDisk({p.x + step_m * d[0], p.y + step_m * d[1]});
      const double v = scorer_.EveSinr(slot, q.x, q.y);
      ++best.evaluations;
      if (v > best_v) {
        best_v = v;
        best_p = q;
      }
    }
    if (best_v > value) {
      p = best_p;
      value = best_v;
    } else {
      step_m *= 0.5;
    }
  }
  if (value > best.sinr) {
    best.sinr = value;
    best.position_m = {p.x, p.y};
  }
}

bool WorstCaseSearch::NewtonZero(const SlotState& slot, Point start, double limit_m, Point& zero) {
  // Solve g_Je(x, y)^H w_J = 0 (two real equations, two unknowns) by Newton
  // with a forward-difference Jacobian; the gain is smooth on the grid scale.
  Point p = start;
  const double h = std::max(1e-7, 1e-6 * limit_m);
  for (int it = 0; it < 30; ++it) {
    const std::complex<double> f = scorer_.EveAt(slot, p.x, p.y).jammer_array_gain;
    const std::complex<double> fx = (scorer_.EveAt(slot, p.x + h, p.y).jammer_array_gain - f) / h;
    const std::complex<double> fy = (scorer_.EveAt(slot, p.x, p.y + h).jammer_array_gain - f) / h;
    const double det = fx.real() * fy.imag() - fy.real() * fx.imag();
    if (!(std::abs(det) > 0.0)) return false;
    // [fx fy] [dx dy]^T = -f in real 2x2 form.
    const double dx = (-f.real() * fy.imag() + fy.real() * f.imag()) / det;
    const double dy = (-fx.real() * f.imag() + fx.imag() * f.real()) / det;
    p = {p.x + dx, p.y + dy};
    if (std::hypot(p.x - start.x, p.y - start.y) > limit_m) return false;
    if (std::hypot(dx, dy) < 1e-10) {
      zero = p;
      return true;
    }
  }
  return false;
}

WorstCaseResult WorstCaseSearch::Find(const SlotState& slot) {
  WorstCaseResult best;
  const Scenario& s = scorer_.scenario();
  if (radius_m_ == 0.0) {
    best.sinr = scorer_.EveSinr(slot, center_.x(), center_.y());
    best.rate_bps_per_hz = Rate_bps_per_hz(best.sinr);
    best.position_m = center_;
    best.evaluations = 1;
    return best;
  }

  // Grid step from the fastest phase variation of either array over the disk:
  // an element at array distance D (in half wavelengths) changes phase by
  // pi D |du| and |du| <= |dq| / distance.
  const double rho_uav = (center_ - slot.q_J_m.head<2>()).norm();
  const double d_uav = std::hypot(slot.q_J_m.z(), std::max(rho_uav - radius_m_, 0.0));
  const Eigen::Vector3d& q_B = s.base_station.position_m;
  const double d_bs = std::hypot(q_B.z(), std::max((center_ - q_B.head<2>()).norm() - radius_m_, 0.0));
  const int span_uav = (s.jammer.nx - 1) + (s.jammer.ny - 1);
  const int span_bs = s.base_station.num_antennas - 1;
  double step = radius_m_ / options_.min_points_per_radius;
  if (span_uav > 0) step = std::min(step, options_.phase_step_rad * d_uav / (kPi * span_uav));
  if (span_bs > 0) step = std::min(step, options_.phase_step_rad * d_bs / (kPi * span_bs));
  step = std::max(step, radius_m_ / options_.max_points_per_radius);

  // Square grid covering the disk plus one ring of cells, so that zeros just
  // outside (which push the maximum onto the boundary) are seen too.
  const int m = static_cast<int>(std::ceil(radius_m_ / step)) + 1;
  const int side = 2 * m + 1;
  sinr_.assign(side * side, 0.0);
  gain_.assign(side * side, {0.0, 0.0});
  inside_.assign(side * side, 0);
  const double keep_r2 = (radius_m_ + 1.5 * step) * (radius_m_ + 1.5 * step);
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      const double dx = (i - m) * step, dy = (j - m) * step;
      const double r2 = dx * dx + dy * dy;
      if (r2 > keep_r2) continue;
      const EveLink link = scorer_.EveAt(slot, center_.x() + dx, center_.y() + dy);
      ++best.evaluations;
      const int idx = i * side + j;
      gain_[idx] = link.jammer_array_gain;
      sinr_[idx] = link.sinr;
      inside_[idx] = r2 <= radius_m_ * radius_m_ ? 1 : 2;  // 2: evaluated, outside the disk
    }
  }

  // Grid-local maxima inside the disk, best first.
  order_.clear();
  for (int i = 1; i + 1 < side; ++i) {
    for (int j = 1; j + 1 < side; ++j) {
      const int idx = i * side + j;
      if (inside_[idx] != 1) continue;
      bool is_max = true;
      for (int di = -1; di <= 1 && is_max; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          const int nb = idx + di * side + dj;
          if (nb != idx && inside_[nb] == 1 && sinr_[nb] > sinr_[idx]) {
            is_max = false;
            break;
          }
        }
      }
      if (is_max) order_.push_back(idx);
    }
  }
  std::sort(order_.begin(), order_.end(), [this](int a, int b) { return sinr_[a] > sinr_[b]; });
  const int grid_count = std::min<int>(options_.refine_count, static_cast<int>(order_.size()));
  for (int c = 0; c < grid_count; ++c) {
    const int idx = order_[c];
    Refine(slot, {center_.x() + (idx / side - m) * step, center_.y() + (idx % side - m) * step}, 0.5 * step,
           best);
  }

  // The boundary circle at the grid's resolution; its local maxima are
  // refined too (a maximum on the boundary need not be near a grid point).
  const int circle_n = std::max(16, static_cast<int>(std::ceil(2.0 * kPi * radius_m_ / step)));
  std::vector<std::pair<double, double>>& circle = circle_;
  circle.resize(circle_n);
  for (int k = 0; k < circle_n; ++k) {
    const double a = 2.0 * kPi * k / circle_n;
    circle[k] = {a, scorer_.EveSinr(slot, center_.x() + radius_m_ * std::cos(a), center_.y() + radius_m_ * std::sin(a))};
    ++best.evaluations;
  }
  order_.clear();
  for (int k = 0; k < circle_n; ++k) {
    const double v = circle[k].second;
    if (v >= circle[(k + circle_n - 1) % circle_n].second && v >= circle[(k + 1) % circle_n].second) order_.push_back(k);
  }
  std::sort(order_.begin(), order_.end(), [&circle](int a, int b) { return circle[a].second > circle[b].second; });
  const int circle_count = std::min<int>(options_.refine_count, static_cast<int>(order_.size()));
  for (int c = 0; c < circle_count; ++c) {
    const double a = circle[order_[c]].first;
    Refine(slot, {center_.x() + radius_m_ * std::cos(a), center_.y() + radius_m_ * std::sin(a)},
           0.5 * step, best);
  }

  // Zeros of the jamming gain: needle peaks of the eve rate.
  zeros_.clear();
  if (slot.beam_norm_sq > 0.0 && s.jammer.power_w > 0.0) {
    for (int i = 0; i + 1 < side; ++i) {
      for (int j = 0; j + 1 < side; ++j) {
        const int c00 = i * side + j, c10 = c00 + side, c11 = c10 + 1, c01 = c00 + 1;
        if (!inside_[c00] || !inside_[c10] || !inside_[c11] || !inside_[c01]) continue;
        const double winding = PhaseStep(gain_[c00], gain_[c10]) + PhaseStep(gain_[c10], gain_[c11]) +
                               PhaseStep(gain_[c11], gain_[c01]) + PhaseStep(gain_[c01], gain_[c00]);
        // A grid-local minimum of |gain| at the cell's first corner also
        // seeds Newton: two close zeros of opposite sign cancel the winding.
        bool local_min = false;
        if (std::abs(winding) < kPi && i > 0 && j > 0) {
          local_min = true;
          const double a0 = std::norm(gain_[c00]);
          for (int di = -1; di <= 1 && local_min; ++di) {
            for (int dj = -1; dj <= 1; ++dj) {
              const int nb = c00 + di * side + dj;
              if (nb != c00 && inside_[nb] && std::norm(gain_[nb]) < a0) {
                local_min = false;
                break;
              }
            }
          }
        }
        if (std::abs(winding) < kPi && !local_min) continue;
        const Point seed = local_min ? Point{center_.x() + (i - m) * step, center_.y() + (j - m) * step}
                                     : Point{center_.x() + (i - m + 0.5) * step, center_.y() + (j - m + 0.5) * step};
        Point zero{};
        if (!NewtonZero(slot, seed, 2.0 * step, zero)) continue;
        const double r = std::hypot(zero.x - center_.x(), zero.y - center_.y());
        if (r > radius_m_ + 2.0 * step) continue;
        const bool seen = std::any_of(zeros_.begin(), zeros_.end(), [&zero](const Point& z) {
          return std::hypot(z.x - zero.x, z.y - zero.y) < 1e-6;
        });
        if (seen) continue;
        zeros_.push_back(zero);
        // The peak is millimetres across, so start small; a zero outside the
        // disk starts from its projection, at most its distance away.
        Refine(slot, zero, std::min(0.5 * step, std::max(1e-3, r - radius_m_)), best);
      }
    }
  }
  best.jamming_zeros = static_cast<int>(zeros_.size());
  best.rate_bps_per_hz = Rate_bps_per_hz(best.sinr);
  return best;
}

}  // namespace uavsec
