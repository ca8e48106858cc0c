#include "models/slot_scorer.hpp"

#include <cmath>
#include <complex>
#include <initializer_list>
#include <stdexcept>
#include <string>

#include "models/channel.hpp"
#include "models/rates.hpp"
#include "models/rotation.hpp"

namespace uavsec {
namespace {

// A received power P(x, y) = scale * d^-alpha * |g(u)^H w|^2 at ground point
// (x, y, 0) from a transmitter at `o` whose array has axes X and Y (world
// vectors; Y = 0 for the BS's ULA), with its first and second derivatives.
struct PowerJet {
  double p, p_x, p_y, p_xx, p_xy, p_yy;
};

PowerJet LinkPowerJet(const UniformPlanarArray& array, const std::complex<double>* w, const Eigen::Vector3d& o,
                      const Eigen::Vector3d& X, const Eigen::Vector3d& Y, double scale, double alpha, double x,
                      double y) {
  const double r[3] = {x - o.x(), y - o.y(), -o.z()};
  const double d2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
  const double inv = 1.0 / std::sqrt(d2), inv3 = inv * inv * inv, inv5 = inv3 * inv * inv;
  // u = A . r / d for A = X, Y; its derivatives in x_i (i = 0, 1), with
  // dr/dx_i = e_i:  u_i = A_i / d - s r_i / d^3,
  //   u_ij = -(A_i r_j + A_j r_i) / d^3 - s delta_ij / d^3 + 3 s r_i r_j / d^5.
  struct Dir {
    double u, d[2], dd[3];  // dd: xx, xy, yy
  };
  auto direction = [&](const Eigen::Vector3d& A) {
    const double s = A.x() * r[0] + A.y() * r[1] + A.z() * r[2];
    Dir v;
    v.u = s * inv;
    for (int i = 0; i < 2; ++i) v.d[i] = A[i] * inv - s * r[i] * inv3;
    v.dd[0] = -2.0 * A[0] * r[0] * inv3 - s * inv3 + 3.0 * s * r[0] * r[0] * inv5;
    v.dd[1] = -(A[0] * r[1] + A[1] * r[0]) * inv3 + 3.0 * s * r[0] * r[1] * inv5;
    v.dd[2] = -2.0 * A[1] * r[1] * inv3 - s * inv3 + 3.0 * s * r[1] * r[1] * inv5;
    return v;
  };
  const Dir ux = direction(X), uy = direction(Y);
  const UniformPlanarArray::GainJet gj = array.GainWithDerivatives(ux.u, uy.u, w);
  // The gain's derivatives in (x, y) by the chain rule.
  std::complex<double> g_d[2], g_dd[3];
  for (int i = 0; i < 2; ++i) g_d[i] = gj.g_x * ux.d[i] + gj.g_y * uy.d[i];
  const int ii[3] = {0, 0, 1}, jj[3] = {0, 1, 1};
  for (int k = 0; k < 3; ++k) {
    const int i = ii[k], j = jj[k];
    g_dd[k] = gj.g_xx * (ux.d[i] * ux.d[j]) + gj.g_xy * (ux.d[i] * uy.d[j] + ux.d[j] * uy.d[i]) +
              gj.g_yy * (uy.d[i] * uy.d[j]) + gj.g_x * ux.dd[k] + gj.g_y * uy.dd[k];
  }
  // Q = |g|^2: Q_i = 2 Re(conj(g) g_i), Q_ij = 2 Re(conj(g_j) g_i + conj(g) g_ij).
  const double q = std::norm(gj.g);
  double q_d[2], q_dd[3];
  for (int i = 0; i < 2; ++i) q_d[i] = 2.0 * (std::conj(gj.g) * g_d[i]).real();
  for (int k = 0; k < 3; ++k) q_dd[k] = 2.0 * (std::conj(g_d[jj[k]]) * g_d[ii[k]] + std::conj(gj.g) * g_dd[k]).real();
  // D = (d^2)^(-alpha/2): D_i = -alpha r_i / d^2 D, D_ij = D (alpha (alpha + 2) r_i r_j / d^4 - alpha delta_ij / d^2).
  const double dl = scale * std::pow(d2, -0.5 * alpha);
  const double inv_d2 = 1.0 / d2;
  double dl_d[2], dl_dd[3];
  for (int i = 0; i < 2; ++i) dl_d[i] = -alpha * r[i] * inv_d2 * dl;
  for (int k = 0; k < 3; ++k) {
    const int i = ii[k], j = jj[k];
    dl_dd[k] = dl * (alpha * (alpha + 2.0) * r[i] * r[j] * inv_d2 * inv_d2 - (i == j ? alpha * inv_d2 : 0.0));
  }
  PowerJet out;
  out.p = dl * q;
  out.p_x = dl_d[0] * q + dl * q_d[0];
  out.p_y = dl_d[1] * q + dl * q_d[1];
  double* dd[3] = {&out.p_xx, &out.p_xy, &out.p_yy};
  for (int k = 0; k < 3; ++k) {
    const int i = ii[k], j = jj[k];
    *dd[k] = dl_dd[k] * q + dl_d[i] * q_d[j] + dl_d[j] * q_d[i] + dl * q_dd[k];
  }
  return out;
}

PowerJet Scaled(PowerJet j, double factor) {
  for (double* v : {&j.p, &j.p_x, &j.p_y, &j.p_xx, &j.p_xy, &j.p_yy}) *v *= factor;
  return j;
}

}  // namespace

SlotScorer::SlotScorer(const World& world)
    : world_(world),
      scenario_(&world_.scenario()),
      env_(world_.environment()),
      ma_(scenario_->jammer.nx, scenario_->jammer.ny),
      bs_(scenario_->base_station.num_antennas, 1),
      beta0_(scenario_->beta0()),
      noise_user_w_(scenario_->noise_user_w()),
      noise_eve_w_(scenario_->noise_eve_w()) {
  const Scenario& scenario = *scenario_;
  const Eigen::Vector3d u = (scenario.user.position_m - scenario.base_station.position_m).normalized();
  w_B_ = MrtBeam(bs_.Response(u.x(), u.y()));
  bs_user_factor_ = Factor(scenario.base_station.position_m, scenario.user.position_m);
  bs_eve_nominal_factor_ = Factor(scenario.base_station.position_m, scenario.eve.nominal_position_m);
  // The bound's two BS signals: fixed nodes, so the same in every slot.
  const PathLossParams& a = scenario.path_loss;
  auto bs_gain = [&](const Eigen::Vector3d& p_WR) {
    const Eigen::Vector3d from_bs = p_WR - scenario.base_station.position_m;
    return std::norm(bs_.Gain(from_bs.x() / from_bs.norm(), 0.0, w_B_.data()));
  };
  const Eigen::Vector3d& q_u = scenario.user.position_m;
  const Eigen::Vector3d& q_e = scenario.eve.nominal_position_m;
  bs_signal_user_w_ = scenario.base_station.power_w *
                      PathGain(beta0_, (q_u - scenario.base_station.position_m).norm(), a.bs_user) * bs_gain(q_u) *
                      bs_user_factor_;
  const double d_bs_e = BoundBsEveDistance_m(scenario.bs_height_m(),
                                             (q_e - scenario.base_station.position_m).head<2>().norm(),
                                             scenario.eve.radius_m);
  bs_signal_eve_bound_w_ =
      scenario.base_station.power_w * PathGain(beta0_, d_bs_e, a.bs_eve) * bs_gain(q_e) * bs_eve_nominal_factor_;
}

SlotState SlotScorer::PrepareSlot(const Eigen::Vector3d& q_J_m, const Eigen::Vector3d& phi_rad,
                                  const Eigen::VectorXcd& w_J) const {
  if (w_J.size() != ma_.size()) {
    throw std::logic_error("SlotScorer::PrepareSlot: beam has " + std::to_string(w_J.size()) +
                                " entries, the array has " + std::to_string(ma_.size()));
  }
  const Eigen::Matrix3d R_WA = ArrayOrientation(phi_rad);
  SlotState s;
  s.q_J_m = q_J_m;
  // Only u_x and u_y enter the response, so only the first two rows of
  // R_WA^T (the panel's X' and Y' axes in world coordinates) are kept.
  s.x_axis_W = R_WA.col(0);
  s.y_axis_W = R_WA.col(1);
  s.w_J = w_J;
  s.beam_norm_sq = w_J.squaredNorm();
  s.user_link_factor = Factor(q_J_m, scenario_->user.position_m);
  s.eve_nominal_link_factor = Factor(q_J_m, scenario_->eve.nominal_position_m);
  return s;
}

EveLink SlotScorer::Link(const SlotState& slot, const Eigen::Vector3d& p_WR, double d_bs_m, double d_jammer_m,
                         double alpha_bs, double alpha_jammer, double noise_w, double bs_factor,
                         double jam_factor) const {
  const Eigen::Vector3d from_bs = p_WR - scenario_->base_station.position_m;
  const Eigen::Vector3d from_uav = p_WR - slot.q_J_m;
  const double bs_dir = from_bs.x() / from_bs.norm();  // ULA along world x: only u_x matters
  const double inv_uav = 1.0 / from_uav.norm();
  const std::complex<double> bs_af = bs_.Gain(bs_dir, 0.0, w_B_.data());
  EveLink link;
  link.jammer_array_gain =
      ma_.Gain(slot.x_axis_W.dot(from_uav) * inv_uav, slot.y_axis_W.dot(from_uav) * inv_uav, slot.w_J.data());
  // Without a map both factors are exactly 1: the products are bit-identical to open ground.
  const double bs_gain = PathGain(beta0_, d_bs_m, alpha_bs) * std::norm(bs_af) * bs_factor;
  const double jam_gain = PathGain(beta0_, d_jammer_m, alpha_jammer) * std::norm(link.jammer_array_gain) * jam_factor;
  link.sinr = Sinr(scenario_->base_station.power_w, bs_gain, scenario_->jammer.power_w, jam_gain, noise_w);
  return link;
}

double SlotScorer::UserRate_bps_per_hz(const SlotState& slot) const {
  const Eigen::Vector3d& q_u = scenario_->user.position_m;
  const double d_bs = (q_u - scenario_->base_station.position_m).norm();
  const double d_uav = (q_u - slot.q_J_m).norm();
  const PathLossParams& a = scenario_->path_loss;
  return Rate_bps_per_hz(
      Link(slot, q_u, d_bs, d_uav, a.bs_user, a.jammer_user, noise_user_w_, bs_user_factor_, slot.user_link_factor)
          .sinr);
}

double SlotScorer::EveRateBound_bps_per_hz(const SlotState& slot) const {
  const Eigen::Vector3d& q_e = scenario_->eve.nominal_position_m;
  const double eps = scenario_->eve.radius_m;
  const double rho_bs = (q_e - scenario_->base_station.position_m).head<2>().norm();
  const double rho_uav = (q_e - slot.q_J_m).head<2>().norm();
  // The bound's d_Je uses the scenario's H_J, not the plan's z (conventions).
  const double d_bs = BoundBsEveDistance_m(scenario_->bs_height_m(), rho_bs, eps);
  const double d_uav = BoundJammerEveDistance_m(scenario_->mission.altitude_m, rho_uav, eps);
  const PathLossParams& a = scenario_->path_loss;
  return Rate_bps_per_hz(Link(slot, q_e, d_bs, d_uav, a.bs_eve, a.jammer_eve, noise_eve_w_, bs_eve_nominal_factor_,
                              slot.eve_nominal_link_factor)
                             .sinr);
}

void SlotScorer::ResponsesToUserAndEve(const Eigen::Vector3d& q_J_m, const Eigen::Vector3d& phi_rad,
                                       Eigen::VectorXcd& g_user, Eigen::VectorXcd& g_eve) const {
  const Eigen::Matrix3d R_WA = ArrayOrientation(phi_rad);
  auto response = [&](const Eigen::Vector3d& p_WR) {
    const Eigen::Vector3d u = (p_WR - q_J_m).normalized();
    return ma_.Response(R_WA.col(0).dot(u), R_WA.col(1).dot(u));
  };
  g_user = response(scenario_->user.position_m);
  g_eve = response(scenario_->eve.nominal_position_m);
}

BoundLinkBudget SlotScorer::BoundBudget(const Eigen::Vector3d& q_J_m, const Eigen::Vector3d& phi_rad) const {
  const Scenario& s = *scenario_;
  const PathLossParams& a = s.path_loss;
  const Eigen::Vector3d& q_u = s.user.position_m;
  const Eigen::Vector3d& q_e = s.eve.nominal_position_m;
  const double eps = s.eve.radius_m;
  BoundLinkBudget b;
  ResponsesToUserAndEve(q_J_m, phi_rad, b.g_user, b.g_eve);
  b.bs_signal_user_w = bs_signal_user_w_;
  b.bs_signal_eve_w = bs_signal_eve_bound_w_;
  b.jam_user_link_factor = Factor(q_J_m, q_u);
  b.jam_eve_link_factor = Factor(q_J_m, q_e);
  b.jam_user_w_per_gain =
      s.jammer.power_w * PathGain(beta0_, (q_u - q_J_m).norm(), a.jammer_user) * b.jam_user_link_factor;
  const double d_j_e = BoundJammerEveDistance_m(s.mission.altitude_m, (q_e - q_J_m).head<2>().norm(), eps);
  b.jam_eve_w_per_gain = s.jammer.power_w * PathGain(beta0_, d_j_e, a.jammer_eve) * b.jam_eve_link_factor;
  b.noise_user_w = noise_user_w_;
  b.noise_eve_w = noise_eve_w_;
  return b;
}

double SlotScorer::EveSignalLineOfSight_w(double x_m, double y_m) const {
  const Eigen::Vector3d& q_B = scenario_->base_station.position_m;
  const double dx = x_m - q_B.x(), dy = y_m - q_B.y(), dz = -q_B.z();
  const double d2 = dx * dx + dy * dy + dz * dz;
  const std::complex<double> af = bs_.Gain(dx / std::sqrt(d2), 0.0, w_B_.data());
  // beta0 d^-alpha as (d^2)^(-alpha/2): one pow, no extra sqrt.
  return scenario_->base_station.power_w * beta0_ * std::pow(d2, -0.5 * scenario_->path_loss.bs_eve) * std::norm(af);
}

double SlotScorer::EveSignal_w(double x_m, double y_m, const LinkFactorMap* bs_links) const {
  const double p = EveSignalLineOfSight_w(x_m, y_m);
  if (!env_) return p;
  const Eigen::Vector3d& q_B = scenario_->base_station.position_m;
  return p * (LinkFactorMap::Serves(bs_links, q_B) ? bs_links->Factor(*env_, x_m, y_m)
                                       : env_->LinkPowerFactor(q_B, Eigen::Vector3d(x_m, y_m, 0.0)));
}

std::complex<double> SlotScorer::JammingArrayGain(const SlotState& slot, double x_m, double y_m) const {
  const double dx = x_m - slot.q_J_m.x(), dy = y_m - slot.q_J_m.y(), dz = -slot.q_J_m.z();
  const double inv = 1.0 / std::sqrt(dx * dx + dy * dy + dz * dz);
  const double u_x = (slot.x_axis_W.x() * dx + slot.x_axis_W.y() * dy + slot.x_axis_W.z() * dz) * inv;
  const double u_y = (slot.y_axis_W.x() * dx + slot.y_axis_W.y() * dy + slot.y_axis_W.z() * dz) * inv;
  return ma_.Gain(u_x, u_y, slot.w_J.data());
}

Jamming SlotScorer::JammingLineOfSight(const SlotState& slot, double x_m, double y_m) const {
  const double dx = x_m - slot.q_J_m.x(), dy = y_m - slot.q_J_m.y(), dz = -slot.q_J_m.z();
  const double d2 = dx * dx + dy * dy + dz * dz;
  Jamming j;
  j.array_gain = JammingArrayGain(slot, x_m, y_m);
  j.power_w = scenario_->jammer.power_w * beta0_ * std::pow(d2, -0.5 * scenario_->path_loss.jammer_eve) *
              std::norm(j.array_gain);
  return j;
}

Jamming SlotScorer::JammingAt(const SlotState& slot, double x_m, double y_m, const LinkFactorMap* uav_links) const {
  Jamming j = JammingLineOfSight(slot, x_m, y_m);
  if (env_) {
    j.power_w *= LinkFactorMap::Serves(uav_links, slot.q_J_m) ? uav_links->Factor(*env_, x_m, y_m)
                                                  : env_->LinkPowerFactor(slot.q_J_m, Eigen::Vector3d(x_m, y_m, 0.0));
  }
  return j;
}

EveSinrJet SlotScorer::EveSinrWithDerivatives(const SlotState& slot, double x_m, double y_m,
                                               const LinkFactorMap* bs_links, const LinkFactorMap* uav_links) const {
  const Scenario& sc = *scenario_;
  const Eigen::Vector3d& q_B = sc.base_station.position_m;
  PowerJet s = LinkPowerJet(bs_, w_B_.data(), q_B, Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero(),
                            sc.base_station.power_w * beta0_, sc.path_loss.bs_eve, x_m, y_m);
  PowerJet j = LinkPowerJet(ma_, slot.w_J.data(), slot.q_J_m, slot.x_axis_W, slot.y_axis_W,
                            sc.jammer.power_w * beta0_, sc.path_loss.jammer_eve, x_m, y_m);
  if (env_) {
    const Eigen::Vector3d p(x_m, y_m, 0.0);
    s = Scaled(s, LinkFactorMap::Serves(bs_links, q_B) ? bs_links->Factor(*env_, x_m, y_m)
                                                       : env_->LinkPowerFactor(q_B, p));
    j = Scaled(j, LinkFactorMap::Serves(uav_links, slot.q_J_m) ? uav_links->Factor(*env_, x_m, y_m)
                                                               : env_->LinkPowerFactor(slot.q_J_m, p));
  }
  // log gamma = log S - log(J + sigma^2): gradients S_i / S - J_i / N, and
  // Hessians S_ij / S - S_i S_j / S^2 - J_ij / N + J_i J_j / N^2, N = J + sigma^2.
  EveSinrJet out;
  out.sinr = EveSinrFrom(s.p, j.p);
  out.log_sinr = std::log(out.sinr + 1e-300);
  const double n = j.p + noise_eve_w_;
  const double is = s.p > 0.0 ? 1.0 / s.p : 0.0, in = 1.0 / n;
  const double sx = s.p_x * is, sy = s.p_y * is, jx = j.p_x * in, jy = j.p_y * in;
  out.grad_x = sx - jx;
  out.grad_y = sy - jy;
  out.hess_xx = s.p_xx * is - sx * sx - j.p_xx * in + jx * jx;
  out.hess_xy = s.p_xy * is - sx * sy - j.p_xy * in + jx * jy;
  out.hess_yy = s.p_yy * is - sy * sy - j.p_yy * in + jy * jy;
  return out;
}

EveLink SlotScorer::EveAt(const SlotState& slot, double x_m, double y_m) const {
  const Jamming j = JammingAt(slot, x_m, y_m);
  return {EveSinrFrom(EveSignal_w(x_m, y_m), j.power_w), j.array_gain};
}

double SlotScorer::EveRate_bps_per_hz(const SlotState& slot, double x_m, double y_m) const {
  return Rate_bps_per_hz(EveSinr(slot, x_m, y_m));
}

}  // namespace uavsec
