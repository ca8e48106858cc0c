#include "models/rotor_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace uavsec {

void RotorDynamicsParams::Check(const FieldChecker& c) const {
  c.Positive("mass_kg", mass_kg);
  c.Positive("max_accel_mps2", max_accel_mps2);
  c.NonNegative("position_gain_per_s2", position_gain_per_s2);
  c.Positive("velocity_gain_per_s", velocity_gain_per_s);
  c.InRange("gravity_mps2", gravity_mps2, 0.1, 100.0);
  // Looser than 1e-2 the integrated energy means little; the solver also
  // gets no useful error control.
  c.Positive("rtol", rtol) && c.Require(rtol <= 1e-2, "rtol", FieldChecker::Format(rtol), "must be <= 0.01");
  c.Positive("atol", atol);
}

void RotorDynamicsParams::Validate() const { ValidateByCheck("RotorDynamicsParams", *this); }

Eigen::Vector3d TrackingAcceleration(const RotorDynamicsParams& params, double max_speed_mps,
                                     const SegmentReference& ref, double t_s, const Eigen::Vector3d& p_m,
                                     const Eigen::Vector3d& v_mps) {
  const Eigen::Vector3d p_ref = ref.from_m + (t_s - ref.t0_s) * ref.velocity_mps;
  Eigen::Vector3d a = params.position_gain_per_s2 * (p_ref - p_m) + params.velocity_gain_per_s * (ref.velocity_mps - v_mps);
  const double norm = a.norm();
  if (norm > params.max_accel_mps2) a *= params.max_accel_mps2 / norm;
  // Speed limit: the part of a that would speed the UAV up fades out
  // linearly between 0.95 V_max and V_max (gone at V_max: it may still turn
  // or brake). A hard switch would chatter at V_max and leave the integrator
  // a discontinuous right-hand side; the ramp keeps it Lipschitz.
  const double speed = v_mps.norm();
  const double ramp_start = 0.95 * max_speed_mps;
  if (speed > ramp_start && speed > 0.0) {
    const Eigen::Vector3d along = v_mps / speed;
    const double push = a.dot(along);
    if (push > 0.0) a -= std::min(1.0, (speed - ramp_start) / (max_speed_mps - ramp_start)) * push * along;
  }
  return a;
}

double ThrustToWeight(const RotorDynamicsParams& params, const Eigen::Vector3d& accel_mps2) {
  return (accel_mps2 + Eigen::Vector3d(0.0, 0.0, params.gravity_mps2)).norm() / params.gravity_mps2;
}

}  // namespace uavsec
