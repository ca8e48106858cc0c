#include "models/rotor_dynamics.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

TEST(RotorDynamicsTest, SteadyLevelFlightNeedsExactlyTheWeight) {
  const RotorDynamicsParams p;
  EXPECT_DOUBLE_EQ(ThrustToWeight(p, Eigen::Vector3d::Zero()), 1.0);
  // With g = 4 m/s^2 and 3 m/s^2 sideways: |(3, 0, 4)| / 4 = 5 / 4 (a 3-4-5 triangle).
  RotorDynamicsParams g4;
  g4.gravity_mps2 = 4.0;
  EXPECT_DOUBLE_EQ(ThrustToWeight(g4, {3.0, 0.0, 0.0}), 1.25);
}

TEST(RotorDynamicsTest, PowerWithThrustByHand) {
  const PropulsionParams p;
  // Hover with kappa: P0 + P1 kappa^(3/2) (the induced power of hover thrust).
  EXPECT_NEAR(PropulsionPowerWithThrust_w(p, 0.0, 1.25), 125.4 + 200.0 * std::pow(1.25, 1.5), 1e-12);
  // 10 m/s with kappa = 1.25: x = 100 / (2 * 2.5669^2) = 7.588433,
  // induced = 200 * 1.25 * sqrt(sqrt(1.25^2 + x^2) - x) = 250 * sqrt(0.102264) = 79.9467 W;
  // blade 130.0444 W and parasite 14.5163 W as at kappa = 1: total 224.5074 W.
  EXPECT_NEAR(PropulsionPowerWithThrust_w(p, 10.0, 1.25), 224.5074, 1e-3);
  EXPECT_GT(PropulsionPowerWithThrust_w(p, 10.0, 1.25), PropulsionPower_w(p, 10.0));
}

TEST(RotorDynamicsTest, TrackingControllerByHand) {
  RotorDynamicsParams p;
  p.position_gain_per_s2 = 1.0;
  p.velocity_gain_per_s = 2.0;
  p.max_accel_mps2 = 100.0;
  SegmentReference ref{{0, 0, 50}, {10, 0, 0}, 0.0};
  // At t = 1 the reference is at (10, 0, 50); the UAV is 1 m behind at 8 m/s:
  // a = 1 * 1 + 2 * (10 - 8) = 5 m/s^2 along x.
  const Eigen::Vector3d a = TrackingAcceleration(p, 15.0, ref, 1.0, {9, 0, 50}, {8, 0, 0});
  EXPECT_TRUE(a.isApprox(Eigen::Vector3d(5, 0, 0)));
  // On the reference at its speed: no acceleration.
  EXPECT_TRUE(TrackingAcceleration(p, 15.0, ref, 1.0, {10, 0, 50}, {10, 0, 0}).isZero(0));
}

TEST(RotorDynamicsTest, AccelerationAndSpeedLimitsHold) {
  RotorDynamicsParams p;
  p.max_accel_mps2 = 2.0;
  SegmentReference ref{{0, 0, 50}, {15, 0, 0}, 0.0};
  const Eigen::Vector3d a = TrackingAcceleration(p, 15.0, ref, 10.0, {0, 0, 50}, {0, 0, 0});
  EXPECT_NEAR(a.norm(), 2.0, 1e-12);
  // At the speed limit the controller may turn but not speed up.
  const Eigen::Vector3d at_limit = TrackingAcceleration(p, 15.0, ref, 10.0, {0, 5, 50}, {15, 0, 0});
  EXPECT_LE(at_limit.x(), 1e-12);
  EXPECT_LT(at_limit.y(), 0.0);
}

TEST(RotorDynamicsTest, DefaultsValidate) {
  EXPECT_NO_THROW(RotorDynamicsParams{}.Validate());
  RotorDynamicsParams p;
  p.max_accel_mps2 = 0.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace uavsec
