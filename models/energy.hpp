#pragma once
/// @file
/// Energy of the MA panel's rotation (paper eqs. 10-11) and of jamming
/// transmission (P_com = P_J |w|^2).

#include <Eigen/Core>

#include "models/validation.hpp"

namespace uavsec {

/// MA rotation power model (paper eq. 10) and gimbal rate limits.
struct MaRotationParams {
  double base_power_w{2.0};                    ///< P_base, drawn while rotating.
  double zeta_w_per_rad{0.05};                 ///< zeta, per rad turned about X'.
  double xi_w_per_rad{0.03};                   ///< xi, per rad turned about Z'.
  double omega_x_rad_per_s{3.141592653589793}; ///< Max rate about X' (not in the paper).
  double omega_z_rad_per_s{3.141592653589793}; ///< Max rate about Z' (not in the paper).

  /// @throws std::invalid_argument naming every field: powers >= 0, rates > 0.
  void Validate() const;
  /// Records every broken rule in `c` (shared with the scenario loader).
  void Check(const FieldChecker& c) const;
};

/// One slot's rotation from phi_prev to phi (only X' and Z' are actuated).
struct MaRotationStep {
  double dphi_x_rad{0.0};  ///< |phi_x[n] - phi_x[n-1]|
  double dphi_z_rad{0.0};  ///< |phi_z[n] - phi_z[n-1]|
  double time_s{0.0};      ///< t_MA = max(dphi_x / omega_x, dphi_z / omega_z)
  double power_w{0.0};     ///< P_MA = P_base + zeta dphi_x + xi dphi_z while rotating, else 0
  double energy_j{0.0};    ///< P_MA t_MA
};

/// Rotation cost of one slot (conventions, "MA rotation"): both axes turn
/// simultaneously at full rate, so the slower axis sets t_MA; nothing is
/// drawn when nothing turns.
MaRotationStep RotateArray(const MaRotationParams& params, const Eigen::Vector3d& phi_prev_rad,
                           const Eigen::Vector3d& phi_rad);

/// E_com[n] = P_J |w[n]|^2 dt, in joules.
double TransmitEnergy_j(double jammer_power_w, double beam_norm_sq, double dt_s);

/// A mission's energy in its three parts and their sum [J]: the one
/// struct behind the bound's score (BoundScore), the evaluator's totals
/// (EvaluationTotals) and a planner's iterations (PlannerIteration).
struct EnergyTotals {
  double propulsion_energy_j{0.0};
  double ma_energy_j{0.0};
  double transmit_energy_j{0.0};
  double total_energy_j{0.0};  ///< the three parts' sum, kept by Add

  /// Adds one slot's parts.
  void Add(double propulsion_j, double ma_j, double transmit_j) {
    propulsion_energy_j += propulsion_j;
    ma_energy_j += ma_j;
    transmit_energy_j += transmit_j;
    total_energy_j = propulsion_energy_j + ma_energy_j + transmit_energy_j;
  }
};

}  // namespace uavsec
