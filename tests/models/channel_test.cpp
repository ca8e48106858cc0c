#include "models/channel.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "models/rotation.hpp"

namespace uavsec {
namespace {

TEST(ChannelTest, Beta0At28GHz) {
  // lambda = 299792458 / 28e9 = 0.0107068735 m; beta0 = (lambda / 4 pi)^2
  // = (8.5202787e-4)^2 = 7.2594817e-7 (about -61.4 dB).
  EXPECT_DOUBLE_EQ(Wavelength_m(28e9), 0.0107068735);
  EXPECT_NEAR(Beta0(Wavelength_m(28e9)), 7.259481705540117e-07, 1e-21);
  EXPECT_NEAR(10 * std::log10(Beta0(Wavelength_m(28e9))), -61.39, 0.01);
}

TEST(ChannelTest, PathGainFollowsPowerLaw) {
  EXPECT_DOUBLE_EQ(PathGain(2e-7, 100.0, 2.0), 2e-11);
  EXPECT_DOUBLE_EQ(PathGain(2e-7, 1.0, 3.5), 2e-7);
  EXPECT_NEAR(PathGain(1.0, 10.0, 2.8), std::pow(10.0, -2.8), 1e-18);
}

TEST(ChannelTest, DbmToWatts) {
  EXPECT_DOUBLE_EQ(DbmToWatts(30.0), 1.0);
  EXPECT_DOUBLE_EQ(DbmToWatts(0.0), 1e-3);
  // -114 dBm = 10^-14.4 W.
  EXPECT_NEAR(DbmToWatts(-114.0), 3.9810717055349695e-15, 1e-28);
}

TEST(ChannelTest, DirectionInArrayAtZeroOrientationInvertsYAndZ) {
  // Receiver straight below: world -z is the array's +Z' (boresight).
  const Eigen::Matrix3d u0 = ArrayOrientation(Eigen::Vector3d::Zero());
  EXPECT_TRUE(DirectionInArray(u0, {0, 0, 50}, {0, 0, 0}).isApprox(Eigen::Vector3d::UnitZ()));
  // Receiver to the north-east below: local (x, -y, -z) of the world direction.
  const Eigen::Vector3d d = DirectionInArray(u0, {0, 0, 50}, {30, 40, 50 - 120});
  EXPECT_TRUE(d.isApprox(Eigen::Vector3d(30, -40, 120) / 130.0, 1e-15));
}

}  // namespace
}  // namespace uavsec
