#include "models/line_maximum.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

LineMaximumOptions Options(double first_step, double tolerance) {
  LineMaximumOptions o;
  o.first_step = first_step;
  o.tolerance = tolerance;
  return o;
}

// A parabola's vertex: the climb brackets it (t = 1, 3, 7), and the
// parabola through the bracket's three points is the function itself, so
// a golden-section search alone (~30 values to 1e-6 from a bracket of 6)
// would need far more values than Brent's method does.
TEST(LineMaximumTest, FindsAParabolasVertexInAFewValues) {
  int calls = 0;
  const auto f = [&](double t) {
    ++calls;
    return 2.0 - (t - 3.7) * (t - 3.7);
  };
  const LineMaximum m = MaximizeAlongRay(f, f(0.0), Options(1.0, 1e-6));
  EXPECT_NEAR(m.t, 3.7, 2e-6);
  EXPECT_NEAR(m.value, 2.0, 1e-10);
  EXPECT_EQ(m.evaluations, calls - 1);  // all but the caller's f(0)
  EXPECT_LE(m.evaluations, 12);
}

// A wall's shadow: the value rises up to t = c and drops beyond it, so the
// supremum is approached from below. The result lies within 2 tolerances
// below the step (Brent's termination test: the best point is at most 2
// tolerances from either end of the final bracket), at the value there.
TEST(LineMaximumTest, ClimbsOntoAStepFromBelow) {
  for (const double c : {0.3, 5.3, 41.0}) {
    const auto f = [c](double t) { return t < c ? t : -1.0; };
    const LineMaximum m = MaximizeAlongRay(f, 0.0, Options(1.0, 1e-6));
    EXPECT_LT(m.t, c) << c;
    EXPECT_GE(m.t, c - 2e-6 - 1e-12) << c;
    EXPECT_EQ(m.value, m.t) << c;
    // Golden sections: 0.618 per value from a bracket of at most 2c + 1.
    EXPECT_LE(m.evaluations, 10 + std::ceil(std::log((2 * c + 1) / 1e-6) / std::log(1.618))) << c;
  }
}

// Falling from the start: nothing tried is higher, so the start it is,
// with its own value (never below it), after the golden sections have
// squeezed the bracket [0, 2] to the tolerance (~30 values, not all 200).
TEST(LineMaximumTest, KeepsTheStartWhenNothingIsHigher) {
  const auto f = [](double t) { return -t; };
  const LineMaximum m = MaximizeAlongRay(f, 0.0, Options(2.0, 1e-6));
  EXPECT_EQ(m.t, 0.0);
  EXPECT_EQ(m.value, 0.0);
  EXPECT_LE(m.evaluations, 10 + std::ceil(std::log(2.0 / 1e-6) / std::log(1.618)));
}

// A start with no value (-inf) is below anything; one that is nan is an
// error, since nothing would ever be higher.
TEST(LineMaximumTest, TakesAnyValueOverAMinusInfinityStartAndRefusesANanOne) {
  const auto f = [](double t) { return -(t - 1.5) * (t - 1.5); };
  const LineMaximum m = MaximizeAlongRay(f, -std::numeric_limits<double>::infinity(), Options(1.0, 1e-6));
  EXPECT_NEAR(m.t, 1.5, 2e-6);
  EXPECT_EQ(m.value, f(m.t));
  EXPECT_THROW(MaximizeAlongRay(f, std::numeric_limits<double>::quiet_NaN(), Options(1.0, 1e-6)),
               std::invalid_argument);
}

// Still rising at the bound: the bound, exactly, with no search after it.
TEST(LineMaximumTest, StopsAtMaxStep) {
  LineMaximumOptions o = Options(1.0, 1e-6);
  o.max_step = 10.0;
  const LineMaximum m = MaximizeAlongRay([](double t) { return t; }, 0.0, o);
  EXPECT_EQ(m.t, 10.0);
  EXPECT_EQ(m.value, 10.0);
  EXPECT_EQ(m.evaluations, 4);  // t = 1, 3, 7, then 15 clamped to 10
}

// A point the function cannot score (nan, -inf) is never higher: it ends
// the climb like a drop, and the result is the edge before it.
TEST(LineMaximumTest, TakesNanAndMinusInfinityAsNotHigher) {
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::infinity()}) {
    const auto f = [bad](double t) { return t < 2.5 ? t : bad; };
    const LineMaximum m = MaximizeAlongRay(f, 0.0, Options(1.0, 1e-6));
    EXPECT_LT(m.t, 2.5);
    EXPECT_GE(m.t, 2.5 - 2e-6 - 1e-12);
    EXPECT_EQ(m.value, m.t);
    EXPECT_LE(m.evaluations, 10 + std::ceil(std::log(3.0 / 1e-6) / std::log(1.618)));  // bracket [0, 3]
  }
}

// Unimodal peaks of random width, place and shape, smooth (p = 2, 4) or
// cusped (p = 1.2): the one maximum, to 2 tolerances, from any first step.
TEST(LineMaximumTest, FindsTheMaximumOfRandomUnimodalFunctions) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 300; ++k) {
    const double c = 40.0 * u(rng), p = 1.2 + 2.8 * u(rng), s = std::exp(6.0 * u(rng) - 3.0);
    const double first = std::exp(8.0 * u(rng) - 5.0), tol = std::exp(-4.0 - 10.0 * u(rng));
    const auto f = [&](double t) { return -s * std::pow(std::abs(t - c), p); };
    const LineMaximum m = MaximizeAlongRay(f, f(0.0), Options(first, tol));
    EXPECT_NEAR(m.t, c, 2.0 * tol + 1e-12) << "case " << k << ": c " << c << ", p " << p << ", first " << first;
    EXPECT_EQ(m.value, f(m.t)) << "case " << k;
    EXPECT_GE(m.value, f(0.0)) << "case " << k;
  }
}

// The bound on values holds in the climb and in the search.
TEST(LineMaximumTest, AsksForNoMoreThanMaxEvaluations) {
  for (const int cap : {1, 2, 5, 17}) {
    int calls = 0;
    LineMaximumOptions o = Options(1e-3, 1e-9);
    o.max_evaluations = cap;
    const LineMaximum m = MaximizeAlongRay(
        [&](double t) {
          ++calls;
          return -(t - 30.0) * (t - 30.0);
        },
        -900.0, o);
    EXPECT_EQ(calls, cap);
    EXPECT_EQ(m.evaluations, cap);
    EXPECT_GE(m.value, -900.0);
    if (m.t != 0.0) {
      EXPECT_EQ(m.value, -(m.t - 30.0) * (m.t - 30.0));
    }
  }
}

TEST(LineMaximumTest, ValidateNamesTheField) {
  const auto message = [](LineMaximumOptions o) {
    try {
      o.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  LineMaximumOptions o;
  EXPECT_EQ(message(o), "");
  o.first_step = 0.0;
  EXPECT_NE(message(o).find("LineMaximumOptions::first_step = 0"), std::string::npos) << message(o);
  o = {};
  o.max_step = 0.5;
  EXPECT_NE(message(o).find("LineMaximumOptions::max_step = 0.5"), std::string::npos) << message(o);
  o = {};
  o.tolerance = -1.0;
  EXPECT_NE(message(o).find("LineMaximumOptions::tolerance = -1"), std::string::npos) << message(o);
  o = {};
  o.max_evaluations = 0;
  EXPECT_NE(message(o).find("LineMaximumOptions::max_evaluations = 0"), std::string::npos) << message(o);
  o = {};
  o.tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message(o).find("LineMaximumOptions::tolerance = nan"), std::string::npos) << message(o);
}

}  // namespace
}  // namespace uavsec
