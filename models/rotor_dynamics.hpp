#pragma once
/// @file
/// Rotary-wing UAV as a point mass under a waypoint-tracking controller, and
/// the propulsion power with the thrust actually needed (docs/model.md,
/// "Rotor dynamics").
///
/// Frames: world W (z up). State: position p_W, velocity v_W. The
/// controller follows the straight segment between two commanded
/// waypoints at the constant speed that joins them in one slot.

#include <Eigen/Core>

#include "models/propulsion.hpp"
#include "models/validation.hpp"

namespace uavsec {

/// Scenario keys under `dynamics:` (all optional, documented defaults).
struct RotorDynamicsParams {
  double mass_kg{2.0};                  ///< m; the paper gives none (a small quadrotor)
  double max_accel_mps2{5.0};           ///< a_max, bound on the commanded acceleration
  double position_gain_per_s2{1.0};     ///< k_p of the tracking controller
  double velocity_gain_per_s{2.0};      ///< k_d; 2 sqrt(k_p) is critically damped
  double gravity_mps2{9.80665};         ///< g
  double rtol{1e-8};                    ///< integrator relative tolerance
  double atol{1e-8};                    ///< integrator absolute tolerance (m, m/s, J)

  void Check(const FieldChecker& c) const;
  /// @throws std::invalid_argument naming every field that breaks its rule.
  void Validate() const;
};

/// Reference motion of one slot: from `from_m` at time t0_s to `to_m` at
/// t0_s + dt_s at constant velocity.
struct SegmentReference {
  Eigen::Vector3d from_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_mps{Eigen::Vector3d::Zero()};
  double t0_s{0.0};
};

/// The controller's acceleration: a = k_p (p_ref - p) + k_d (v_ref - v),
/// clipped to |a| <= a_max; above 0.95 V_max the component of a that would
/// speed the UAV up is faded out, fully at V_max, so |v| never exceeds V_max.
Eigen::Vector3d TrackingAcceleration(const RotorDynamicsParams& params, double max_speed_mps,
                                     const SegmentReference& ref, double t_s, const Eigen::Vector3d& p_m,
                                     const Eigen::Vector3d& v_mps);

/// Thrust-to-weight ratio kappa = |a + g e_z| / g: 1 in steady level
/// flight, more when accelerating or braking in the horizontal plane.
double ThrustToWeight(const RotorDynamicsParams& params, const Eigen::Vector3d& accel_mps2);

}  // namespace uavsec
