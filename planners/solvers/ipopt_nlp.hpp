#pragma once
/// @file
/// The one adapter between uavsec and IPOPT 3.11 (interior-point NLP solver,
/// MUMPS linear solver). A planner block describes a smooth problem
///
///   min_x f(x)   s.t.   x_L <= x <= x_U,   g_L <= g(x) <= g_U
///
/// with callbacks (0-based sparse triplets, like IPOPT's C interface) and
/// gets back the last iterate and a status it can act on. IPOPT's headers
/// stay in ipopt_nlp.cpp: they are large and define names such as `Index`
/// and `Number` that callers have no use for.
///
/// Thread safety: SolveNlp may be called from several threads, but the
/// solves themselves are serialized by a process-wide mutex: IPOPT 3.11
/// calls MUMPS, which is not thread-safe (the IPOPT maintainers added the
/// same guard in 3.14, coin-or/Ipopt#733). The callbacks of one call run on
/// the calling thread.

#include <functional>
#include <string>
#include <vector>

#include "models/validation.hpp"

namespace uavsec {

/// A bound at or beyond this magnitude means "no bound" (IPOPT's default
/// nlp_lower_bound_inf / nlp_upper_bound_inf).
inline constexpr double kNlpInfinity = 1e19;

/// The problem. Every size is checked against num_variables and
/// num_constraints when solving.
struct NlpProblem {
  int num_variables{0};
  int num_constraints{0};
  std::vector<double> x_lower;  ///< size n; -kNlpInfinity for none
  std::vector<double> x_upper;  ///< size n; +kNlpInfinity for none
  std::vector<double> g_lower;  ///< size m; -kNlpInfinity for none (equality: g_lower = g_upper)
  std::vector<double> g_upper;  ///< size m
  std::vector<double> x_start;  ///< size n; IPOPT pushes it strictly inside the bounds
  /// Optional warm start: the multipliers of a solve of a similar problem
  /// (NlpResult's z_lower, z_upper, lambda). Either all three are empty
  /// (IPOPT computes its own start: least-squares constraint multipliers,
  /// bound multipliers of 1) or they have n, n and m entries, and IPOPT
  /// starts from them (warm_start_init_point, pushed inside by
  /// NlpOptions::warm_start_push). They come from the caller, never from an
  /// earlier solve behind its back: the same problem gives the same result
  /// whatever was solved before in the process.
  std::vector<double> z_lower_start;
  std::vector<double> z_upper_start;
  std::vector<double> lambda_start;

  /// Structural non-zeros of dg/dx: entry k is d g[jacobian_rows[k]] / d x[jacobian_cols[k]].
  std::vector<int> jacobian_rows;
  std::vector<int> jacobian_cols;
  /// Lower triangle (row >= col) of the Lagrangian's Hessian
  /// sigma_f grad^2 f + sum_i lambda_i grad^2 g_i. Repeated entries are
  /// summed by IPOPT. Ignored with NlpOptions::exact_hessian = false.
  std::vector<int> hessian_rows;
  std::vector<int> hessian_cols;

  /// Callbacks; x has n entries. They may throw: the exception is passed on
  /// by SolveNlp after IPOPT has returned. A non-finite f or g counts as an
  /// evaluation error, which makes IPOPT shorten its step.
  std::function<double(const double* x)> objective;
  std::function<void(const double* x, double* grad)> gradient;    ///< n values
  std::function<void(const double* x, double* g)> constraints;    ///< m values (unused if m = 0)
  std::function<void(const double* x, double* values)> jacobian;  ///< one per Jacobian entry
  std::function<void(const double* x, double objective_factor, const double* lambda, double* values)>
      hessian;  ///< one per Hessian entry; lambda has m entries; required with exact_hessian
};

struct NlpOptions {
  int max_iterations{3000};  ///< IPOPT max_iter (>= 0; 0 evaluates the start only)
  double tolerance{1e-8};    ///< IPOPT tol (relative KKT error), > 0
  bool exact_hessian{true};  ///< false: limited-memory BFGS (hessian callback unused)
  int print_level{0};        ///< IPOPT print_level 0..12 (0 silent; sb=yes always hides the banner)
  /// IPOPT mumps_mem_percent (>= 0): extra MUMPS workspace in per cent of
  /// its estimate. MUMPS allocates it at every factorization, so a small
  /// problem solves ~1/3 faster with a small value; IPOPT doubles it and
  /// refactorizes if MUMPS runs out (error -9), so a small value is safe.
  int mumps_mem_percent{1000};
  /// IPOPT mu_init (> 0): the barrier parameter it starts from. IPOPT's
  /// default 0.1 suits a cold start; a caller that starts at a feasible point
  /// near the optimum (an SCA round) saves iterations with a smaller one.
  double mu_init{0.1};
  /// IPOPT mumps_scaling (MUMPS ICNTL(8)): 77 (IPOPT's default) lets MUMPS
  /// choose a scaling of every KKT matrix and computes it at every
  /// factorization; 0 scales nothing, which saves that cost for systems
  /// whose rows are already of comparable size. One of -2, 0 .. 8 or 77
  /// (not -1: the caller's scaling arrays, which IPOPT never passes).
  int mumps_scaling{77};
  /// How far a warm start (NlpProblem::z_lower_start, ...) is pushed inside
  /// the bounds and how far its multipliers are kept from zero: IPOPT's
  /// warm_start_bound_push, _bound_frac, _slack_bound_push,
  /// _slack_bound_frac and _mult_bound_push, all one value (IPOPT's default
  /// 1e-3 for each). In (0, 0.5].
  double warm_start_push{1e-3};

  /// @throws std::invalid_argument naming every bad field.
  /// The rules, for Validate() and for a struct that nests this one.
  void Check(const FieldChecker& c) const;
  void Validate() const;
};

/// What the caller can act on. IPOPT's own name is in NlpResult::ipopt_status.
enum class NlpStatus {
  kSolved,      ///< Solve_Succeeded: KKT conditions met to `tolerance`
  kAcceptable,  ///< Solved_To_Acceptable_Level: IPOPT's looser acceptable_tol met
  kFailed,      ///< anything else: infeasible, iteration limit, restoration failure, ...
};

/// "solved", "acceptable", "failed".
std::string ToString(NlpStatus status);

struct NlpResult {
  NlpStatus status{NlpStatus::kFailed};
  std::string ipopt_status;  ///< IPOPT's ApplicationReturnStatus name, e.g. "Infeasible_Problem_Detected"
  std::vector<double> x;     ///< last iterate IPOPT reported (x_start if it never reported one)
  double objective{0.0};     ///< f(x) as IPOPT reported it (NaN if it never did)
  int iterations{0};         ///< IPOPT iterations (0 if the solve never started)
  /// The final multipliers IPOPT reported (empty if it never did): of the
  /// lower and upper variable bounds (n each) and of the constraints (m),
  /// for a warm start of the next, similar problem.
  std::vector<double> z_lower, z_upper, lambda;

  bool converged() const { return status != NlpStatus::kFailed; }
};

/// Solves `problem` with IPOPT (print_level from options, sb=yes,
/// linear_solver mumps, hessian_approximation exact or limited-memory).
/// Options are set programmatically only: a stray ipopt.opt in the working
/// directory is not read.
/// A run-time failure of the solve (infeasible, iteration limit, ...) is a
/// status, not an exception.
/// @throws std::invalid_argument if the problem's sizes or indices are
///   inconsistent or a needed callback is missing, or options are invalid.
/// @throws std::runtime_error naming the IPOPT function if IPOPT cannot be
///   set up (IpoptApplicationFactory, an option rejected, Initialize).
NlpResult SolveNlp(const NlpProblem& problem, const NlpOptions& options = {});

}  // namespace uavsec
