#include "models/energy.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace uavsec {
void MaRotationParams::Check(const FieldChecker& c) const {
  c.NonNegative("base_power_w", base_power_w);
  c.NonNegative("zeta_w_per_rad", zeta_w_per_rad);
  c.NonNegative("xi_w_per_rad", xi_w_per_rad);
  c.Positive("omega_x_rad_per_s", omega_x_rad_per_s);
  c.Positive("omega_z_rad_per_s", omega_z_rad_per_s);
}

void MaRotationParams::Validate() const { ValidateByCheck("MaRotationParams", *this); }

MaRotationStep RotateArray(const MaRotationParams& p, const Eigen::Vector3d& phi_prev_rad,
                           const Eigen::Vector3d& phi_rad) {
  MaRotationStep step;
  step.dphi_x_rad = std::abs(phi_rad.x() - phi_prev_rad.x());
  step.dphi_z_rad = std::abs(phi_rad.z() - phi_prev_rad.z());
  step.time_s = std::max(step.dphi_x_rad / p.omega_x_rad_per_s, step.dphi_z_rad / p.omega_z_rad_per_s);
  if (step.time_s > 0.0) {
    step.power_w = p.base_power_w + p.zeta_w_per_rad * step.dphi_x_rad + p.xi_w_per_rad * step.dphi_z_rad;
  }
  step.energy_j = step.power_w * step.time_s;
  return step;
}

double TransmitEnergy_j(double jammer_power_w, double beam_norm_sq, double dt_s) {
  return jammer_power_w * beam_norm_sq * dt_s;
}

}  // namespace uavsec
