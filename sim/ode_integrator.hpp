#pragma once
/// @file
/// The one adapter to SUNDIALS (ARKODE's explicit Runge-Kutta stepper,
/// ERKStep, SUNDIALS 6.4): adaptive integration of a small non-stiff system
/// y' = f(t, y). Every SUNDIALS call's return code is checked; a failure
/// throws std::runtime_error naming the function and the code. SUNDIALS
/// headers stay in the .cpp.

#include <functional>
#include <memory>

#include <Eigen/Core>

namespace uavsec {

class OdeIntegrator {
 public:
  /// f(t, y, ydot) fills ydot (size entries). It may throw; the exception
  /// is carried through SUNDIALS and rethrown from AdvanceTo.
  using Rhs = std::function<void(double t, const double* y, double* ydot)>;

  struct Stats {
    long steps{0};
    long rhs_evals{0};
  };

  /// @param rtol, atol > 0: ERKStep's scalar tolerances.
  OdeIntegrator(int size, Rhs rhs, double rtol, double atol);
  ~OdeIntegrator();
  OdeIntegrator(const OdeIntegrator&) = delete;
  OdeIntegrator& operator=(const OdeIntegrator&) = delete;

  /// Restarts at (t0, y0), keeping the tolerances.
  void Reset(double t0, const Eigen::VectorXd& y0);

  /// Integrates from the current time to exactly `t_out` (a stop time, so a
  /// right-hand side that changes at t_out is never stepped across).
  const Eigen::VectorXd& AdvanceTo(double t_out);

  double time() const { return t_; }
  const Eigen::VectorXd& state() const { return y_; }
  /// Totals since construction.
  Stats stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double t_{0.0};
  Eigen::VectorXd y_;
};

}  // namespace uavsec
