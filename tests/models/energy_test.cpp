#include "models/energy.hpp"

#include <numbers>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(EnergyTest, RotationByHand) {
  const MaRotationParams p;  // P_base 2 W, zeta 0.05, xi 0.03, omega pi
  const MaRotationStep s = RotateArray(p, {0.1, 0.0, -0.2}, {0.6, 0.0, 0.1});
  EXPECT_DOUBLE_EQ(s.dphi_x_rad, 0.5);
  EXPECT_NEAR(s.dphi_z_rad, 0.3, 1e-15);
  // t_MA = max(0.5 / pi, 0.3 / pi); P_MA = 2 + 0.05 * 0.5 + 0.03 * 0.3 = 2.034 W.
  EXPECT_DOUBLE_EQ(s.time_s, 0.5 / kPi);
  EXPECT_NEAR(s.power_w, 2.034, 1e-15);
  EXPECT_NEAR(s.energy_j, 2.034 * 0.5 / kPi, 1e-15);
}

TEST(EnergyTest, SlowerAxisSetsTheTime) {
  MaRotationParams p;
  p.omega_x_rad_per_s = 1.0;
  p.omega_z_rad_per_s = 0.1;
  const MaRotationStep s = RotateArray(p, {0, 0, 0}, {0.5, 0, 0.2});
  EXPECT_DOUBLE_EQ(s.time_s, 2.0);  // 0.2 / 0.1 > 0.5 / 1
}

TEST(EnergyTest, NoRotationCostsNothing) {
  const MaRotationStep s = RotateArray(MaRotationParams{}, {0.3, 0, 0.3}, {0.3, 0, 0.3});
  EXPECT_EQ(s.time_s, 0.0);
  EXPECT_EQ(s.power_w, 0.0);
  EXPECT_EQ(s.energy_j, 0.0);
}

TEST(EnergyTest, TransmitEnergyByHand) {
  EXPECT_DOUBLE_EQ(TransmitEnergy_j(10.0, 0.25, 1.0), 2.5);
  EXPECT_DOUBLE_EQ(TransmitEnergy_j(10.0, 0.0, 1.0), 0.0);
}

TEST(EnergyTest, DefaultsValidate) {
  EXPECT_NO_THROW(MaRotationParams{}.Validate());
  MaRotationParams p;
  p.omega_z_rad_per_s = -1;
  p.zeta_w_per_rad = -0.1;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace uavsec
