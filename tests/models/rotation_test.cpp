#include "models/rotation.hpp"
#include "tests/models/expect_bug.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace uavsec {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(RotationTest, QuarterTurnsMapAxesAsRightHanded) {
  // Right-handed: Rz(pi/2) x = y, Rx(pi/2) y = z, Ry(pi/2) z = x.
  EXPECT_TRUE((RotZ(kPi / 2) * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-15));
  EXPECT_TRUE((RotX(kPi / 2) * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitZ(), 1e-15));
  EXPECT_TRUE((RotY(kPi / 2) * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX(), 1e-15));
}

TEST(RotationTest, ZeroOrientationFacesDownWithInvertedY) {
  const Eigen::Matrix3d u = ArrayOrientation(Eigen::Vector3d::Zero());
  EXPECT_TRUE(u.isApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix(), 0));
}

TEST(RotationTest, OrientationIsARotationTimesTheMount) {
  const Eigen::Matrix3d u = ArrayOrientation({0.3, 0.0, -1.1});
  EXPECT_NEAR((u.transpose() * u - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(u.determinant(), 1.0, 1e-15);  // diag(1,-1,-1) has det +1
}

TEST(RotationTest, PhiXTiltsBoresightTowardPlusYThenPhiZTurnsIt) {
  // Boresight U e_z = Rz(pz) Rx(px) (-e_z) = (-sin pz sin px, cos pz sin px, -cos px).
  const double px = 0.4, pz = 0.25;
  const Eigen::Vector3d b = ArrayOrientation({px, 0, pz}) * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(b.x(), -std::sin(pz) * std::sin(px), 1e-15);
  EXPECT_NEAR(b.y(), std::cos(pz) * std::sin(px), 1e-15);
  EXPECT_NEAR(b.z(), -std::cos(px), 1e-15);
}

TEST(RotationTest, BoresightAnglesPointTheNormalAtAChosenDirection) {
  for (const Eigen::Vector3d& raw : {Eigen::Vector3d(50, 100, -50), Eigen::Vector3d(-30, -80, -50),
                                     Eigen::Vector3d(70, -5, -10), Eigen::Vector3d(-1, 0, -2),
                                     Eigen::Vector3d(3, 4, 0)}) {
    const Eigen::Vector3d d = raw.normalized();
    const Eigen::Vector3d phi = BoresightAngles(d);
    EXPECT_LE(std::abs(phi.x()), kPi / 2);
    EXPECT_LE(std::abs(phi.z()), kPi / 2);
    EXPECT_EQ(phi.y(), 0.0);
    EXPECT_TRUE((ArrayOrientation(phi) * Eigen::Vector3d::UnitZ()).isApprox(d, 1e-14)) << raw.transpose();
  }
}

TEST(RotationTest, BoresightAnglesStraightDownAreZero) {
  EXPECT_TRUE(BoresightAngles(-Eigen::Vector3d::UnitZ()).isZero(0));
}

TEST(RotationTest, BoresightAnglesRejectUpwardOrNonUnitDirections) {
  test_support::ExpectBug([] { BoresightAngles(Eigen::Vector3d::UnitZ()); });
  test_support::ExpectBug([] { BoresightAngles(Eigen::Vector3d(0, 0, -2)); });
}

}  // namespace
}  // namespace uavsec
