#include "planners/solvers/ipopt_nlp.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace uavsec {
namespace {

// Hock-Schittkowski problem 71 (IPOPT's own example):
//   min x0 x3 (x0 + x1 + x2) + x2
//   s.t. x0 x1 x2 x3 >= 25,  x0^2 + x1^2 + x2^2 + x3^2 = 40,  1 <= x <= 5,
// start (1, 5, 5, 1); optimum f* = 17.0140173 at
// (1, 4.74299963, 3.82114998, 1.37940829) (Hock & Schittkowski 1981).
NlpProblem Hs071() {
  NlpProblem p;
  p.num_variables = 4;
  p.num_constraints = 2;
  p.x_lower = {1, 1, 1, 1};
  p.x_upper = {5, 5, 5, 5};
  p.g_lower = {25, 40};
  p.g_upper = {kNlpInfinity, 40};
  p.x_start = {1, 5, 5, 1};
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 4; ++c) p.jacobian_rows.push_back(r), p.jacobian_cols.push_back(c);
  }
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c <= r; ++c) p.hessian_rows.push_back(r), p.hessian_cols.push_back(c);
  }
  p.objective = [](const double* x) { return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]; };
  p.gradient = [](const double* x, double* g) {
    g[0] = x[0] * x[3] + x[3] * (x[0] + x[1] + x[2]);
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1;
    g[3] = x[0] * (x[0] + x[1] + x[2]);
  };
  p.constraints = [](const double* x, double* g) {
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
  };
  p.jacobian = [](const double* x, double* v) {
    v[0] = x[1] * x[2] * x[3], v[1] = x[0] * x[2] * x[3], v[2] = x[0] * x[1] * x[3], v[3] = x[0] * x[1] * x[2];
    v[4] = 2 * x[0], v[5] = 2 * x[1], v[6] = 2 * x[2], v[7] = 2 * x[3];
  };
  // Lower triangle row by row: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3).
  p.hessian = [](const double* x, double s, const double* l, double* v) {
    v[0] = s * 2 * x[3] + l[1] * 2;
    v[1] = s * x[3] + l[0] * x[2] * x[3];
    v[2] = l[1] * 2;
    v[3] = s * x[3] + l[0] * x[1] * x[3];
    v[4] = l[0] * x[0] * x[3];
    v[5] = l[1] * 2;
    v[6] = s * (2 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2];
    v[7] = s * x[0] + l[0] * x[0] * x[2];
    v[8] = s * x[0] + l[0] * x[0] * x[1];
    v[9] = l[1] * 2;
  };
  return p;
}

// min (x0 - 2)^2 + (x1 + 1)^2  s.t.  x0 + x1 <= 0.5,  0 <= x0 <= 1,  x1 >= 0.
// The unconstrained minimum (2, -1) is cut off by the bound x1 >= 0 and the
// constraint, both active at the optimum (0.5, 0): f* = 1.5^2 + 1^2 = 3.25.
NlpProblem BoundedQp() {
  NlpProblem p;
  p.num_variables = 2;
  p.num_constraints = 1;
  p.x_lower = {0, 0};
  p.x_upper = {1, kNlpInfinity};
  p.g_lower = {-kNlpInfinity};
  p.g_upper = {0.5};
  p.x_start = {0.2, 0.2};
  p.jacobian_rows = {0, 0};
  p.jacobian_cols = {0, 1};
  p.hessian_rows = {0, 1};
  p.hessian_cols = {0, 1};
  p.objective = [](const double* x) { return (x[0] - 2) * (x[0] - 2) + (x[1] + 1) * (x[1] + 1); };
  p.gradient = [](const double* x, double* g) { g[0] = 2 * (x[0] - 2), g[1] = 2 * (x[1] + 1); };
  p.constraints = [](const double* x, double* g) { g[0] = x[0] + x[1]; };
  p.jacobian = [](const double*, double* v) { v[0] = 1, v[1] = 1; };
  p.hessian = [](const double*, double s, const double*, double* v) { v[0] = 2 * s, v[1] = 2 * s; };
  return p;
}

TEST(IpoptNlp, Hs071ExactHessianReachesKnownOptimum) {
  const NlpResult r = SolveNlp(Hs071());
  EXPECT_EQ(r.status, NlpStatus::kSolved);
  EXPECT_EQ(r.ipopt_status, "Solve_Succeeded");
  EXPECT_NEAR(r.objective, 17.0140173, 1e-6);
  ASSERT_EQ(r.x.size(), 4u);
  EXPECT_NEAR(r.x[0], 1.0, 1e-7);
  EXPECT_NEAR(r.x[1], 4.74299963, 1e-6);
  EXPECT_NEAR(r.x[2], 3.82114998, 1e-6);
  EXPECT_NEAR(r.x[3], 1.37940829, 1e-6);
  EXPECT_GT(r.iterations, 0);
  EXPECT_TRUE(r.converged());
}

TEST(IpoptNlp, Hs071LimitedMemoryAgrees) {
  NlpProblem p = Hs071();
  p.hessian = nullptr;  // not needed without the exact Hessian
  NlpOptions o;
  o.exact_hessian = false;
  const NlpResult r = SolveNlp(p, o);
  ASSERT_TRUE(r.converged()) << r.ipopt_status;
  EXPECT_NEAR(r.objective, 17.0140173, 1e-6);
}

TEST(IpoptNlp, ConvexQpWithActiveBoundAndConstraint) {
  const NlpResult r = SolveNlp(BoundedQp());
  ASSERT_EQ(r.status, NlpStatus::kSolved) << r.ipopt_status;
  EXPECT_NEAR(r.x[0], 0.5, 1e-7);
  EXPECT_NEAR(r.x[1], 0.0, 1e-7);
  EXPECT_NEAR(r.objective, 3.25, 1e-7);
}

// SolveNlp re-solves a problem of the previous one's structure with the same
// IPOPT application (ReOptimizeTNLP). That must not change any result: the
// same problem solved right after another of its structure, after one of
// another structure (a fresh application) and twice in a row gives the
// same iterate bit for bit, and a callback's exception in between does
// not poison the next solve.
TEST(IpoptNlp, ReusedApplicationGivesTheFreshResult) {
  NlpProblem a = Hs071();
  NlpProblem b = Hs071();
  b.x_start = {2, 4, 4, 2};
  b.x_upper = {5, 4.5, 5, 5};
  const NlpResult flush = SolveNlp(BoundedQp());  // another structure: the next solve is fresh
  ASSERT_TRUE(flush.converged());
  const NlpResult fresh = SolveNlp(b);
  ASSERT_TRUE(fresh.converged()) << fresh.ipopt_status;
  EXPECT_NEAR(fresh.x[1], 4.5, 1e-7);  // the tightened bound is active
  ASSERT_TRUE(SolveNlp(a).converged());
  const NlpResult reused = SolveNlp(b);  // after a, same structure: reused
  EXPECT_EQ(reused.x, fresh.x);
  EXPECT_EQ(reused.objective, fresh.objective);
  EXPECT_EQ(reused.iterations, fresh.iterations);
  NlpProblem bad = Hs071();
  bad.constraints = [](const double*, double*) { throw std::domain_error("constraint blew up"); };
  EXPECT_THROW(SolveNlp(bad), std::domain_error);
  const NlpResult after = SolveNlp(b);
  EXPECT_EQ(after.x, fresh.x);
  EXPECT_EQ(after.iterations, fresh.iterations);
}

// BoundedQp's multipliers by hand. IPOPT's Lagrangian is
// f + lambda^T g - z_L^T (x - x_L) + z_U^T (x - x_U): at (0.5, 0) x0 is
// strictly inside [0, 1] (z = 0), so d/dx0: -3 + lambda = 0, lambda = 3; and
// d/dx1: 2 + lambda - z_L1 = 0, z_L1 = 5 (the active bound x1 >= 0).
TEST(IpoptNlp, MultipliersOfTheQpByHand) {
  const NlpResult r = SolveNlp(BoundedQp());
  ASSERT_TRUE(r.converged()) << r.ipopt_status;
  ASSERT_EQ(r.lambda.size(), 1u);
  ASSERT_EQ(r.z_lower.size(), 2u);
  ASSERT_EQ(r.z_upper.size(), 2u);
  EXPECT_NEAR(r.lambda[0], 3.0, 1e-6);
  EXPECT_NEAR(r.z_lower[0], 0.0, 1e-6);
  EXPECT_NEAR(r.z_lower[1], 5.0, 1e-6);
  EXPECT_NEAR(r.z_upper[0], 0.0, 1e-6);
  EXPECT_EQ(r.z_upper[1], 0.0);  // no upper bound: no multiplier
}

// A warm start from a solution's own multipliers: from the optimum it
// needs fewer iterations than the same start without them (IPOPT's
// least-squares multipliers and bound multipliers of 1, same x and mu), and
// from a perturbed point it finds the same optimum. MUMPS without its
// scaling solves these problems to the same point.
TEST(IpoptNlp, WarmStartFromTheOptimumIsShorterAndAgrees) {
  for (const int scaling : {77, 0}) {
    NlpOptions o;
    o.mumps_scaling = scaling;
    const NlpResult cold = SolveNlp(Hs071(), o);
    ASSERT_EQ(cold.status, NlpStatus::kSolved) << cold.ipopt_status;
    EXPECT_NEAR(cold.objective, 17.0140173, 1e-6) << "mumps_scaling " << scaling;
    o.mu_init = 1e-9;
    o.warm_start_push = 1e-9;
    NlpProblem p = Hs071();
    p.x_start = cold.x;
    const NlpResult control = SolveNlp(p, o);  // the same start, no multipliers
    ASSERT_EQ(control.status, NlpStatus::kSolved) << control.ipopt_status;
    p.z_lower_start = cold.z_lower;
    p.z_upper_start = cold.z_upper;
    p.lambda_start = cold.lambda;
    const NlpResult warm = SolveNlp(p, o);
    ASSERT_EQ(warm.status, NlpStatus::kSolved) << warm.ipopt_status;
    EXPECT_LT(warm.iterations, control.iterations) << "mumps_scaling " << scaling;
    p.x_start = {1.2, 4.5, 4.0, 1.2};  // away from the optimum, the multipliers kept
    o.mu_init = 1e-5;
    o.warm_start_push = 1e-5;
    const NlpResult moved = SolveNlp(p, o);
    ASSERT_EQ(moved.status, NlpStatus::kSolved) << moved.ipopt_status;
    EXPECT_NEAR(moved.objective, cold.objective, 1e-7);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(moved.x[i], cold.x[i], 1e-6) << i;
  }
}

// The warm start's options are set for every solve: a re-solve by the same
// application gives a fresh application's result to the bit, and a cold
// solve after a warm one is cold again.
TEST(IpoptNlp, WarmStartIsTheProblemsNotTheApplications) {
  const NlpResult cold = SolveNlp(Hs071());
  ASSERT_TRUE(cold.converged());
  NlpProblem warm_problem = Hs071();
  warm_problem.x_start = {1.1, 4.6, 3.9, 1.4};
  warm_problem.z_lower_start = cold.z_lower;
  warm_problem.z_upper_start = cold.z_upper;
  warm_problem.lambda_start = cold.lambda;
  ASSERT_TRUE(SolveNlp(BoundedQp()).converged());  // another structure: the next solve is fresh
  const NlpResult fresh = SolveNlp(warm_problem);
  ASSERT_TRUE(fresh.converged()) << fresh.ipopt_status;
  const NlpResult reused = SolveNlp(warm_problem);
  EXPECT_EQ(reused.x, fresh.x);
  EXPECT_EQ(reused.iterations, fresh.iterations);
  EXPECT_EQ(reused.lambda, fresh.lambda);
  const NlpResult cold_again = SolveNlp(Hs071());
  EXPECT_EQ(cold_again.x, cold.x);
  EXPECT_EQ(cold_again.iterations, cold.iterations);
}

TEST(IpoptNlp, InfeasibleProblemIsReportedNotHidden) {
  // x0^2 + x1^2 <= -1 has no solution.
  NlpProblem p;
  p.num_variables = 2;
  p.num_constraints = 1;
  p.x_lower = {-kNlpInfinity, -kNlpInfinity};
  p.x_upper = {kNlpInfinity, kNlpInfinity};
  p.g_lower = {-kNlpInfinity};
  p.g_upper = {-1.0};
  p.x_start = {1.0, 1.0};
  p.jacobian_rows = {0, 0};
  p.jacobian_cols = {0, 1};
  p.hessian_rows = {0, 1};
  p.hessian_cols = {0, 1};
  p.objective = [](const double* x) { return x[0] + x[1]; };
  p.gradient = [](const double*, double* g) { g[0] = 1, g[1] = 1; };
  p.constraints = [](const double* x, double* g) { g[0] = x[0] * x[0] + x[1] * x[1]; };
  p.jacobian = [](const double* x, double* v) { v[0] = 2 * x[0], v[1] = 2 * x[1]; };
  p.hessian = [](const double*, double, const double* l, double* v) { v[0] = 2 * l[0], v[1] = 2 * l[0]; };
  const NlpResult r = SolveNlp(p);
  EXPECT_EQ(r.status, NlpStatus::kFailed);
  EXPECT_FALSE(r.converged());
  EXPECT_EQ(r.ipopt_status, "Infeasible_Problem_Detected");
  EXPECT_EQ(ToString(r.status), "failed");
}

TEST(IpoptNlp, IterationLimitIsAFailureWithItsName) {
  NlpOptions o;
  o.max_iterations = 1;
  const NlpResult r = SolveNlp(Hs071(), o);
  EXPECT_EQ(r.status, NlpStatus::kFailed);
  EXPECT_EQ(r.ipopt_status, "Maximum_Iterations_Exceeded");
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(r.x.size(), 4u);  // the last iterate is still returned
}

TEST(IpoptNlp, CallbackExceptionIsPassedOn) {
  NlpProblem p = BoundedQp();
  p.constraints = [](const double*, double*) { throw std::domain_error("constraint blew up"); };
  EXPECT_THROW(SolveNlp(p), std::domain_error);
}

// A malformed problem is the caller's bug: std::logic_error (exit 1), never
// std::invalid_argument, which the CLI reports as bad input (exit 2).
std::string BugMessage(const NlpProblem& p) {
  try {
    SolveNlp(p);
  } catch (const std::invalid_argument& e) {
    ADD_FAILURE() << "read as bad input: " << e.what();
  } catch (const std::logic_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no throw";
  return "";
}

TEST(IpoptNlp, MalformedProblemIsABugNotBadInput) {
  NlpProblem p = BoundedQp();
  p.x_start.pop_back();
  EXPECT_NE(BugMessage(p).find("SolveNlp: "), std::string::npos);
  p = BoundedQp();
  p.hessian_rows = {0, 0};
  p.hessian_cols = {0, 1};  // (0, 1) is above the diagonal
  const std::string m = BugMessage(p);
  EXPECT_NE(m.find("above the diagonal"), std::string::npos) << m;
  p = BoundedQp();
  p.hessian = nullptr;
  EXPECT_NE(BugMessage(p).find("SolveNlp: "), std::string::npos);
  p = BoundedQp();
  p.z_lower_start = {0.0, 0.0};  // a warm start needs all three
  const std::string w = BugMessage(p);
  EXPECT_NE(w.find("warm start"), std::string::npos) << w;
}

TEST(IpoptNlp, OptionsValidate) {
  EXPECT_NO_THROW(NlpOptions{}.Validate());
  NlpOptions o;
  o.tolerance = -1.0;
  o.print_level = 13;
  o.mumps_scaling = 9;
  o.warm_start_push = 0.0;
  try {
    o.Validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("NlpOptions::tolerance = -1"), std::string::npos) << what;
    EXPECT_NE(what.find("print_level = 13"), std::string::npos) << what;
    EXPECT_NE(what.find("mumps_scaling = 9"), std::string::npos) << what;
    o = NlpOptions{};
    o.mumps_scaling = -1;  // the caller's scaling arrays: IPOPT never passes any
    EXPECT_THROW(o.Validate(), std::invalid_argument);
    EXPECT_NE(what.find("warm_start_push = 0"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace uavsec
