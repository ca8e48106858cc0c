#include "models/rotor_dynamics.hpp"

#include <cmath>
#include <vector>

namespace uavsec {

void RotorDynamicsParams::Check(const FieldChecker& c) const {
  c.Positive("mass_kg", mass_kg);
  c.Positive("max_accel_mps2", max_accel_mps2);
  c.NonNegative("position_gain_per_s2", position_gain_per_s2);
  c.Positive("velocity_gain_per_s", velocity_gain_per_s);
  c.Positive("gravity_mps2", gravity_mps2);
  c.Positive("rtol", rtol);
  c.Positive("atol", atol);
}

void RotorDynamicsParams::Validate() const {
  std::vector<FieldIssue> issues;
  Check(FieldChecker(&issues, ""));
  ThrowIfIssues("RotorDynamicsParams", issues);
}

Eigen::Vector3d TrackingAcceleration(const RotorDynamicsParams& params, double max_speed_mps,
                                     const SegmentReference& ref, double t_s, const Eigen::Vector3d& p_m,
                                     const Eigen::Vector3d& v_mps) {
  const Eigen::Vector3d p_ref = ref.from_m + (t_s - ref.t0_s) * ref.velocity_mps;
  Eigen::Vector3d a = params.position_gain_per_s2 * (p_ref - p_m) + params.velocity_gain_per_s * (ref.velocity_mps - v_mps);
  const double norm = a.norm();
  if (norm > params.max_accel_mps2) a *= params.max_accel_mps2 / norm;
  const double speed = v_mps.norm();
  if (speed >= max_speed_mps && speed > 0.0) {
    const Eigen::Vector3d along = v_mps / speed;
    const double push = a.dot(along);
    if (push > 0.0) a -= push * along;  // may still turn or brake, not speed up
  }
  return a;
}

double ThrustToWeight(const RotorDynamicsParams& params, const Eigen::Vector3d& accel_mps2) {
  return (accel_mps2 + Eigen::Vector3d(0.0, 0.0, params.gravity_mps2)).norm() / params.gravity_mps2;
}

}  // namespace uavsec
