#pragma once
/// @file
/// Rotary-wing propulsion power in steady level flight (paper eq. 9, from
/// Zeng, Xu and Zhang, "Energy minimization for wireless communication with
/// rotary-wing UAV", IEEE TWC 2019).

#include "models/validation.hpp"

namespace uavsec {

/// Parameters of paper eq. 9; names follow the paper's symbols.
struct PropulsionParams {
  double p0_w{125.4};                  ///< P_0, blade profile power in hover.
  double p1_w{200.0};                  ///< P_1, induced power in hover.
  double u_tip_sq_m2_per_s2{8100.0};   ///< U_tip^2, rotor blade tip speed squared.
  double v0_mps{2.5669};               ///< v_0, mean rotor induced velocity in hover.
  double drag_ratio{0.6};              ///< r_drag (d_0), fuselage drag ratio.
  double air_density_kg_per_m3{1.225}; ///< rho.
  double rotor_solidity{0.05};         ///< S.
  double rotor_disc_area_m2{0.79};     ///< A.

  /// @throws std::invalid_argument naming every field that is not finite
  /// or breaks its range (p0, p1, drag, rho, S, A >= 0; U_tip^2, v0 > 0).
  void Validate() const;
  /// Records every broken rule in `c` (shared with the scenario loader).
  void Check(const FieldChecker& c) const;
};

/// P_UAV(v) = P0 (1 + 3 v^2 / U_tip^2)
///          + P1 (sqrt(1 + v^4 / (4 v0^4)) - v^2 / (2 v0^2))^(1/2)
///          + 0.5 r_drag rho S A v^3          [W], v >= 0 in m/s.
/// P_UAV(0) = P0 + P1 (hover). The induced term is evaluated in a
/// cancellation-free form so it stays accurate at high speed.
double PropulsionPower_w(const PropulsionParams& params, double speed_mps);

/// The same model with the thrust actually needed (Zeng, Xu and Zhang,
/// IEEE TWC 2019, the rotary-wing power with thrust-to-weight ratio kappa):
/// P = P0 (1 + 3 v^2 / U_tip^2)
///   + P1 kappa (sqrt(kappa^2 + v^4 / (4 v0^4)) - v^2 / (2 v0^2))^(1/2)
///   + 0.5 r_drag rho S A v^3          [W], kappa > 0.
/// kappa = 1 (steady level flight) is paper eq. 9: PropulsionPower_w.
double PropulsionPowerWithThrust_w(const PropulsionParams& params, double speed_mps, double kappa);

}  // namespace uavsec
