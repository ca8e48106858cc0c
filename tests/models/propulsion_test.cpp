#include "models/propulsion.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

TEST(PropulsionTest, HoverPowerIsP0PlusP1) {
  const PropulsionParams p;  // Table I
  EXPECT_DOUBLE_EQ(PropulsionPower_w(p, 0.0), 125.4 + 200.0);
}

TEST(PropulsionTest, TenMetresPerSecondByHand) {
  // blade    125.4 (1 + 3 * 100 / 8100)                      = 130.04444
  // induced  x = 100 / (2 * 2.5669^2) = 7.58843;
  //          200 sqrt(sqrt(1 + x^2) - x) = 200 * 0.256137      =  51.22740
  // parasite 0.5 * 0.6 * 1.225 * 0.05 * 0.79 * 1000           =  14.51625
  EXPECT_NEAR(PropulsionPower_w(PropulsionParams{}, 10.0), 195.78809162354878, 1e-9);
}

TEST(PropulsionTest, MinimumPowerIsBetweenHoverAndMaxSpeed) {
  const PropulsionParams p;
  // The rotary-wing curve dips below hover power at moderate speed, then rises.
  EXPECT_LT(PropulsionPower_w(p, 10.0), PropulsionPower_w(p, 0.0));
  EXPECT_LT(PropulsionPower_w(p, 10.0), PropulsionPower_w(p, 15.0));
  EXPECT_NEAR(PropulsionPower_w(p, 15.0), 219.05302371341483, 1e-9);
}

TEST(PropulsionTest, InducedTermStaysAccurateAtHighSpeed) {
  // At 300 m/s, x = v^2 / (2 v0^2) = 6830 and the textbook sqrt(1 + x^2) - x
  // cancels 8 digits in double. Reference: the textbook form in long double
  // (19 digits, so 11 remain).
  PropulsionParams p;
  p.p0_w = 0.0;
  p.drag_ratio = 0.0;
  const long double v = 300.0L, v0 = p.v0_mps;
  const long double x = v * v / (2 * v0 * v0);
  const long double reference = p.p1_w * std::sqrt(std::sqrt(1 + x * x) - x);
  EXPECT_NEAR(PropulsionPower_w(p, 300.0), static_cast<double>(reference), 1e-10 * static_cast<double>(reference));
}

TEST(PropulsionTest, DefaultsValidateAndBadFieldsAreNamed) {
  EXPECT_NO_THROW(PropulsionParams{}.Validate());
  PropulsionParams p;
  p.v0_mps = 0.0;
  try {
    p.Validate();
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "Invalid configuration. PropulsionParams::v0_mps = 0. Violated constraint: must be > 0");
  }
}

}  // namespace
}  // namespace uavsec
