#include "models/worst_case_certificate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <queue>
#include <vector>

#include "models/environment.hpp"
#include "models/rates.hpp"

namespace uavsec {
namespace {

constexpr double kPi = std::numbers::pi;

struct Cell {
  double x0, x1, y0, y1;
  double upper_sinr;
  bool operator<(const Cell& o) const { return upper_sinr < o.upper_sinr; }  // max-heap
};

// Distance from (px, py) to the rectangle, and to its farthest corner.
double NearDistance(double px, double py, const Cell& c) {
  const double dx = std::max({c.x0 - px, 0.0, px - c.x1}), dy = std::max({c.y0 - py, 0.0, py - c.y1});
  return std::hypot(dx, dy);
}
double FarDistance(double px, double py, const Cell& c) {
  return std::hypot(std::max(std::abs(c.x0 - px), std::abs(c.x1 - px)),
                    std::max(std::abs(c.y0 - py), std::abs(c.y1 - py)));
}

}  // namespace

void CertificateOptions::Check(const FieldChecker& c) const {
  c.Positive("gap_bps_per_hz", gap_bps_per_hz);
  c.AtLeast("max_cells", max_cells, 1);
  c.AtLeast("initial_cells_per_side", initial_cells_per_side, 1);
}

void CertificateOptions::Validate() const { ValidateByCheck("CertificateOptions", *this); }

WorstCaseCertifier::WorstCaseCertifier(const SlotScorer& scorer, CertificateOptions options)
    : scorer_(scorer), options_((options.Validate(), options)) {
  const Eigen::VectorXcd& w_B = scorer.bs_beam();
  const double mid = 0.5 * (static_cast<double>(w_B.size()) - 1.0);
  for (Eigen::Index n = 0; n < w_B.size(); ++n) {
    bs_lipschitz_ += kPi * std::abs(w_B[n]) * std::abs(n - mid);
    bs_abs_sum_ += std::abs(w_B[n]);
  }
}

CertifiedWorstCase WorstCaseCertifier::Certify(const SlotState& slot, const WorstCaseResult* hint) const {
  const Scenario& s = scorer_.scenario();
  const Environment* env = scorer_.environment();
  const Eigen::Vector2d centre = s.eve.nominal_position_m.head<2>();
  const double radius = s.eve.radius_m;
  const Eigen::Vector3d& q_B = s.base_station.position_m;
  const Eigen::Vector3d& q_J = slot.q_J_m;
  const double beta0 = s.beta0(), noise = scorer_.noise_eve_w();
  const double alpha_b = s.path_loss.bs_eve, alpha_j = s.path_loss.jammer_eve;
  const UniformPlanarArray& ma = scorer_.ma_array();
  const UniformPlanarArray& bs = scorer_.bs_array();

  CertifiedWorstCase out;
  auto consider = [&](double x, double y) {
    const double r = scorer_.EveRate_bps_per_hz(slot, x, y);
    if (r > out.best_found_bps_per_hz) {
      out.best_found_bps_per_hz = r;
      out.best_position_m = {x, y};
    }
  };
  if (hint != nullptr) {
    out.best_found_bps_per_hz = hint->rate_bps_per_hz;
    out.best_position_m = hint->position_m;
  }
  if (radius == 0.0) {
    out.best_found_bps_per_hz = out.upper_bound_bps_per_hz = scorer_.EveRate_bps_per_hz(slot, centre.x(), centre.y());
    out.best_position_m = centre;
    out.cells = 1;
    out.certified = true;
    return out;
  }
  // The MA's Lipschitz constant, phases centred on the panel's middle.
  const bool jamming = slot.beam_norm_sq > 0.0 && s.jammer.power_w > 0.0;
  double ma_lipschitz = 0.0;
  {
    const double ax = 0.5 * (ma.nx() - 1), by = 0.5 * (ma.ny() - 1);
    for (int a = 0; a < ma.nx(); ++a) {
      for (int b = 0; b < ma.ny(); ++b) {
        const double m = std::abs(slot.w_J[a * ma.ny() + b]);
        ma_lipschitz += kPi * m * std::hypot(a - ax, b - by);
      }
    }
  }

  // Upper bound of gamma over the cell (clipped in place to the disk's
  // extent), or a negative value if the cell misses the disk.
  auto bound = [&](Cell& c) {
    // Clip to the bounding box of cell ∩ disk: at the row (column) nearest
    // the centre the disk is widest.
    const double ny_off = std::max({c.y0 - centre.y(), 0.0, centre.y() - c.y1});
    const double nx_off = std::max({c.x0 - centre.x(), 0.0, centre.x() - c.x1});
    if (ny_off > radius || nx_off > radius) return -1.0;
    const double half_x = std::sqrt(radius * radius - ny_off * ny_off);
    const double half_y = std::sqrt(radius * radius - nx_off * nx_off);
    c.x0 = std::max(c.x0, centre.x() - half_x);
    c.x1 = std::min(c.x1, centre.x() + half_x);
    c.y0 = std::max(c.y0, centre.y() - half_y);
    c.y1 = std::min(c.y1, centre.y() + half_y);
    if (c.x0 > c.x1 || c.y0 > c.y1 || NearDistance(centre.x(), centre.y(), c) > radius) return -1.0;
    // The BS signal's upper bound.
    const double d_b = std::hypot(NearDistance(q_B.x(), q_B.y(), c), q_B.z());
    double u_lo = 1.0, u_hi = -1.0;
    const double dy_near = std::max({c.y0 - q_B.y(), 0.0, q_B.y() - c.y1});
    const double dy_far = std::max(std::abs(c.y0 - q_B.y()), std::abs(c.y1 - q_B.y()));
    for (const double dx : {c.x0 - q_B.x(), c.x1 - q_B.x()}) {
      for (const double dy : {dy_near, dy_far}) {
        const double u = dx / std::sqrt(dx * dx + dy * dy + q_B.z() * q_B.z());
        u_lo = std::min(u_lo, u);
        u_hi = std::max(u_hi, u);
      }
    }
    const double u_mid = 0.5 * (u_lo + u_hi);
    const double af = std::min(bs_abs_sum_, std::abs(bs.Gain(u_mid, 0.0, scorer_.bs_beam().data())) +
                                               bs_lipschitz_ * 0.5 * (u_hi - u_lo));
    const double signal = s.base_station.power_w * beta0 * std::pow(d_b, -alpha_b) * af * af;  // F_B <= 1
    // The jamming's lower bound.
    double jam = 0.0;
    if (jamming) {
      const double cx = 0.5 * (c.x0 + c.x1), cy = 0.5 * (c.y0 + c.y1);
      const double half_diag = 0.5 * std::hypot(c.x1 - c.x0, c.y1 - c.y0);
      const double d_near = std::hypot(NearDistance(q_J.x(), q_J.y(), c), q_J.z());
      const double d_far = std::hypot(FarDistance(q_J.x(), q_J.y(), c), q_J.z());
      const double g = std::abs(scorer_.JammingArrayGain(slot, cx, cy)) - ma_lipschitz * half_diag / d_near;
      if (g > 0.0) {
        double factor = 1.0;
        if (env != nullptr) {
          factor = env->HullClear(q_J, {c.x0, c.y0}, {c.x1, c.y1}) ? 1.0 : env->MinLinkPowerFactor(d_far);
        }
        jam = s.jammer.power_w * beta0 * std::pow(d_far, -alpha_j) * g * g * factor;
      }
    }
    return signal / (jam + noise) * (1.0 + 1e-12);
  };
  auto point_in_disk = [&](const Cell& c) {
    double x = 0.5 * (c.x0 + c.x1), y = 0.5 * (c.y0 + c.y1);
    const double dx = x - centre.x(), dy = y - centre.y(), r = std::hypot(dx, dy);
    if (r > radius) {
      x = centre.x() + dx * radius / r;
      y = centre.y() + dy * radius / r;
    }
    return Eigen::Vector2d(x, y);
  };

  std::priority_queue<Cell> open;
  auto push = [&](Cell c) {
    const double ub = bound(c);
    ++out.cells;
    if (ub < 0.0) return;
    const Eigen::Vector2d p = point_in_disk(c);
    consider(p.x(), p.y());
    c.upper_sinr = ub;
    if (Rate_bps_per_hz(ub) > out.best_found_bps_per_hz) open.push(c);
  };
  const int n0 = options_.initial_cells_per_side;
  const double side = 2.0 * radius / n0;
  for (int i = 0; i < n0; ++i) {
    for (int j = 0; j < n0; ++j) {
      const double x0 = centre.x() - radius + i * side, y0 = centre.y() - radius + j * side;
      push({x0, i + 1 == n0 ? centre.x() + radius : x0 + side, y0, j + 1 == n0 ? centre.y() + radius : y0 + side,
            0.0});
    }
  }
  while (!open.empty()) {
    const Cell top = open.top();
    const double top_rate = Rate_bps_per_hz(top.upper_sinr);
    if (top_rate <= out.best_found_bps_per_hz + options_.gap_bps_per_hz) {
      out.upper_bound_bps_per_hz = std::max(top_rate, out.best_found_bps_per_hz);
      out.certified = true;
      return out;
    }
    if (out.cells + 4 > options_.max_cells) {
      out.upper_bound_bps_per_hz = top_rate;
      out.certified = false;
      return out;
    }
    open.pop();
    const double xm = 0.5 * (top.x0 + top.x1), ym = 0.5 * (top.y0 + top.y1);
    push({top.x0, xm, top.y0, ym, 0.0});
    push({xm, top.x1, top.y0, ym, 0.0});
    push({top.x0, xm, ym, top.y1, 0.0});
    push({xm, top.x1, ym, top.y1, 0.0});
  }
  // Every cell was dropped below the best point: the best point is the max.
  out.upper_bound_bps_per_hz = out.best_found_bps_per_hz;
  out.certified = true;
  return out;
}

}  // namespace uavsec
