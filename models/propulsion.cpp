#include "models/propulsion.hpp"

#include <cmath>
#include <vector>

namespace uavsec {
void PropulsionParams::Check(const FieldChecker& c) const {
  c.NonNegative("p0_w", p0_w);
  c.NonNegative("p1_w", p1_w);
  c.Positive("u_tip_sq_m2_per_s2", u_tip_sq_m2_per_s2);
  c.Positive("v0_mps", v0_mps);
  c.NonNegative("drag_ratio", drag_ratio);
  c.NonNegative("air_density_kg_per_m3", air_density_kg_per_m3);
  c.NonNegative("rotor_solidity", rotor_solidity);
  c.NonNegative("rotor_disc_area_m2", rotor_disc_area_m2);
}

void PropulsionParams::Validate() const { ValidateByCheck("PropulsionParams", *this); }

double PropulsionPower_w(const PropulsionParams& p, double speed_mps) {
  return PropulsionPowerWithThrust_w(p, speed_mps, 1.0);
}

double PropulsionPowerWithThrust_w(const PropulsionParams& p, double speed_mps, double kappa) {
  const double v2 = speed_mps * speed_mps;
  const double blade = p.p0_w * (1.0 + 3.0 * v2 / p.u_tip_sq_m2_per_s2);
  // With x = v^2 / (2 v0^2): sqrt(kappa^2 + x^2) - x = kappa^2 / (sqrt(kappa^2 + x^2) + x),
  // which is the same number without the cancellation at large x.
  const double x = v2 / (2.0 * p.v0_mps * p.v0_mps);
  const double induced = p.p1_w * kappa * std::sqrt(kappa * kappa / (std::hypot(kappa, x) + x));
  const double parasite =
      0.5 * p.drag_ratio * p.air_density_kg_per_m3 * p.rotor_solidity * p.rotor_disc_area_m2 *
      v2 * speed_mps;
  return blade + induced + parasite;
}

}  // namespace uavsec
