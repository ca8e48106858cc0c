#include "models/rates.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

TEST(RatesTest, SinrByHand) {
  // 100 W * 2e-12 / (10 W * 1e-13 + 1e-12) = 2e-10 / 2e-12 = 100.
  EXPECT_NEAR(Sinr(100.0, 2e-12, 10.0, 1e-13, 1e-12), 100.0, 1e-12);
}

TEST(RatesTest, RateIsLog2OnePlusSinr) {
  EXPECT_DOUBLE_EQ(Rate_bps_per_hz(1.0), 1.0);
  EXPECT_DOUBLE_EQ(Rate_bps_per_hz(3.0), 2.0);
  EXPECT_DOUBLE_EQ(Rate_bps_per_hz(0.0), 0.0);
  // Tiny SINR: log2(1 + x) ~ x / ln 2 to full precision.
  EXPECT_NEAR(Rate_bps_per_hz(1e-12), 1e-12 / std::log(2.0), 1e-24);
}

TEST(RatesTest, SecrecyRateIsClampedAtZero) {
  EXPECT_DOUBLE_EQ(SecrecyRate_bps_per_hz(5.0, 2.0), 3.0);
  EXPECT_DOUBLE_EQ(SecrecyRate_bps_per_hz(2.0, 5.0), 0.0);
}

TEST(RatesTest, BoundDistancesByHand) {
  // BS at 12.5 m, nominal eve 100 m away horizontally, eps = 50: sqrt(12.5^2 + 50^2).
  EXPECT_DOUBLE_EQ(BoundBsEveDistance_m(12.5, 100.0, 50.0), std::sqrt(12.5 * 12.5 + 2500.0));
  // Disk covers the BS foot: the eve can stand right under it.
  EXPECT_DOUBLE_EQ(BoundBsEveDistance_m(12.5, 30.0, 50.0), 12.5);
  // Jammer at 50 m, 30 m from the nominal eve, eps = 50: sqrt(50^2 + 80^2).
  EXPECT_DOUBLE_EQ(BoundJammerEveDistance_m(50.0, 30.0, 50.0), std::sqrt(2500.0 + 6400.0));
}

}  // namespace
}  // namespace uavsec
