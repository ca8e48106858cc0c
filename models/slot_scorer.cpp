#include "models/slot_scorer.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "models/channel.hpp"
#include "models/rates.hpp"
#include "models/rotation.hpp"

namespace uavsec {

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

double SlotScorer::EveSignal_w(double x_m, double y_m, const LinkFactorMap* bs_links) const {
  const Eigen::Vector3d& q_B = scenario_->base_station.position_m;
  const double dx = x_m - q_B.x(), dy = y_m - q_B.y(), dz = -q_B.z();
  const double d2 = dx * dx + dy * dy + dz * dz;
  const std::complex<double> af = bs_.Gain(dx / std::sqrt(d2), 0.0, w_B_.data());
  // beta0 d^-alpha as (d^2)^(-alpha/2): one pow, no extra sqrt.
  const double p =
      scenario_->base_station.power_w * beta0_ * std::pow(d2, -0.5 * scenario_->path_loss.bs_eve) * std::norm(af);
  if (!env_) return p;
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

Jamming SlotScorer::JammingAt(const SlotState& slot, double x_m, double y_m, const LinkFactorMap* uav_links) const {
  const double dx = x_m - slot.q_J_m.x(), dy = y_m - slot.q_J_m.y(), dz = -slot.q_J_m.z();
  const double d2 = dx * dx + dy * dy + dz * dz;
  Jamming j;
  j.array_gain = JammingArrayGain(slot, x_m, y_m);
  j.power_w = scenario_->jammer.power_w * beta0_ * std::pow(d2, -0.5 * scenario_->path_loss.jammer_eve) *
              std::norm(j.array_gain);
  if (env_) {
    j.power_w *= LinkFactorMap::Serves(uav_links, slot.q_J_m) ? uav_links->Factor(*env_, x_m, y_m)
                                                  : env_->LinkPowerFactor(slot.q_J_m, Eigen::Vector3d(x_m, y_m, 0.0));
  }
  return j;
}

EveLink SlotScorer::EveAt(const SlotState& slot, double x_m, double y_m) const {
  const Jamming j = JammingAt(slot, x_m, y_m);
  return {EveSinrFrom(EveSignal_w(x_m, y_m), j.power_w), j.array_gain};
}

double SlotScorer::EveRate_bps_per_hz(const SlotState& slot, double x_m, double y_m) const {
  return Rate_bps_per_hz(EveSinr(slot, x_m, y_m));
}

}  // namespace uavsec
