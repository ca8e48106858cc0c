#include "sim/ode_integrator.hpp"
#include "tests/models/expect_bug.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

TEST(OdeIntegratorTest, FirstOrderVelocityResponseMatchesClosedForm) {
  // v' = k (v_ref - v), v(0) = v0  =>  v(t) = v_ref + (v0 - v_ref) exp(-k t);
  // with x' = v, x(0) = 0: x(t) = v_ref t + (v0 - v_ref) (1 - exp(-k t)) / k.
  const double k = 2.0, v_ref = 10.0, v0 = 3.0;
  OdeIntegrator ode(2, [&](double, const double* y, double* dy) {
    dy[0] = y[1];
    dy[1] = k * (v_ref - y[1]);
  }, 1e-10, 1e-10);
  ode.Reset(0.0, Eigen::Vector2d(0.0, v0));
  for (double t : {0.1, 0.5, 1.0, 2.5, 4.0}) {
    const Eigen::VectorXd& y = ode.AdvanceTo(t);
    EXPECT_DOUBLE_EQ(ode.time(), t);  // stops exactly at the requested time
    EXPECT_NEAR(y[1], v_ref + (v0 - v_ref) * std::exp(-k * t), 1e-8);
    EXPECT_NEAR(y[0], v_ref * t + (v0 - v_ref) * (1 - std::exp(-k * t)) / k, 1e-8);
  }
  EXPECT_GT(ode.stats().steps, 0);
  EXPECT_GE(ode.stats().rhs_evals, ode.stats().steps);
}

TEST(OdeIntegratorTest, ResetRestartsAndKeepsCountingStatistics) {
  OdeIntegrator ode(1, [](double, const double* y, double* dy) { dy[0] = -y[0]; }, 1e-9, 1e-12);
  ode.Reset(0.0, Eigen::VectorXd::Constant(1, 1.0));
  ode.AdvanceTo(1.0);
  const long steps = ode.stats().steps;
  ode.Reset(5.0, Eigen::VectorXd::Constant(1, 2.0));
  EXPECT_NEAR(ode.AdvanceTo(6.0)[0], 2.0 * std::exp(-1.0), 1e-8);
  EXPECT_GT(ode.stats().steps, steps);
}

TEST(OdeIntegratorTest, RhsExceptionReachesTheCaller) {
  OdeIntegrator ode(1, [](double t, const double*, double* dy) {
    if (t > 0.5) throw std::domain_error("rhs gave up");
    dy[0] = 1.0;
  }, 1e-8, 1e-8);
  ode.Reset(0.0, Eigen::VectorXd::Zero(1));
  EXPECT_THROW(ode.AdvanceTo(1.0), std::domain_error);
}

TEST(OdeIntegratorTest, BadArgumentsAreTheCallersBug) {
  auto rhs = [](double, const double*, double* dy) { dy[0] = 0; };
  test_support::ExpectBug([&] { OdeIntegrator(0, rhs, 1e-8, 1e-8); });
  test_support::ExpectBug([&] { OdeIntegrator(1, rhs, 0.0, 1e-8); });
  OdeIntegrator ode(1, rhs, 1e-8, 1e-8);
  test_support::ExpectBug([&] { ode.Reset(0.0, Eigen::VectorXd::Zero(2)); });
}

}  // namespace
}  // namespace uavsec
