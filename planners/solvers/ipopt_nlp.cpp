#include "planners/solvers/ipopt_nlp.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>  // before Statistics(): SolveStatistics is only forward-declared otherwise
#include <IpTNLP.hpp>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>
#include <mutex>
#include <stdexcept>

#include "models/validation.hpp"
#include "planners/solvers/solver_lock.hpp"

namespace uavsec {
namespace {

const char* StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Ipopt_Status";
}

bool WarmStart(const NlpProblem& p) { return !p.z_lower_start.empty(); }

// The TNLP IPOPT calls back into. It forwards to the NlpProblem's callbacks,
// turns a callback's exception into an evaluation error (IPOPT must not see
// C++ exceptions of ours: its catch-all would hide them behind a status) and
// keeps the first one for SolveNlp to rethrow.
class ProblemTnlp final : public Ipopt::TNLP {
 public:
  ProblemTnlp(const NlpProblem& p, NlpResult& result) : p_(&p), result_(&result) {}

  std::exception_ptr error() const { return error_; }
  /// The next solve's problem (of the same structure) and result: IPOPT's
  /// ReOptimizeTNLP wants the TNLP object it saw before.
  void Reset(const NlpProblem& p, NlpResult& result) {
    p_ = &p;
    result_ = &result;
    error_ = nullptr;
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = p_->num_variables;
    m = p_->num_constraints;
    nnz_jac_g = static_cast<Ipopt::Index>(p_->jacobian_rows.size());
    nnz_h_lag = static_cast<Ipopt::Index>(p_->hessian_rows.size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    for (Ipopt::Index i = 0; i < n; ++i) x_l[i] = p_->x_lower[i], x_u[i] = p_->x_upper[i];
    for (Ipopt::Index i = 0; i < m; ++i) g_l[i] = p_->g_lower[i], g_u[i] = p_->g_upper[i];
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_l,
                          Ipopt::Number* z_u, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override {
    // IPOPT asks for multipliers only when SolveNlp set
    // warm_start_init_point, i.e. when the problem has them (sizes checked);
    // it also asks for x alone (the gradient scaling's point).
    if (!init_x || ((init_z || init_lambda) && !WarmStart(*p_))) return false;
    for (Ipopt::Index i = 0; i < n; ++i) x[i] = p_->x_start[i];
    if (init_z) {
      for (Ipopt::Index i = 0; i < n; ++i) z_l[i] = p_->z_lower_start[i], z_u[i] = p_->z_upper_start[i];
    }
    if (init_lambda) {
      for (Ipopt::Index i = 0; i < m; ++i) lambda[i] = p_->lambda_start[i];
    }
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) override {
    return Guard([&] {
      obj_value = p_->objective(x);
      return std::isfinite(obj_value);
    });
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) override {
    return Guard([&] {
      p_->gradient(x, grad_f);
      return AllFinite(grad_f, n);
    });
  }

  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    if (m == 0) return true;
    return Guard([&] {
      p_->constraints(x, g);
      return AllFinite(g, m);
    });
  }

  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index nele_jac, Ipopt::Index* iRow,
                  Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (values == nullptr) {
      for (Ipopt::Index k = 0; k < nele_jac; ++k) iRow[k] = p_->jacobian_rows[k], jCol[k] = p_->jacobian_cols[k];
      return true;
    }
    if (nele_jac == 0) return true;
    return Guard([&] {
      p_->jacobian(x, values);
      return AllFinite(values, nele_jac);
    });
  }

  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index nele_hess, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override {
    if (values == nullptr) {
      for (Ipopt::Index k = 0; k < nele_hess; ++k) iRow[k] = p_->hessian_rows[k], jCol[k] = p_->hessian_cols[k];
      return true;
    }
    if (nele_hess == 0) return true;
    return Guard([&] {
      p_->hessian(x, obj_factor, lambda, values);
      return AllFinite(values, nele_hess);
    });
  }

  // Stops IPOPT (User_Requested_Stop) once a callback has thrown.
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    return !error_;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number* z_l,
                         const Ipopt::Number* z_u, Ipopt::Index m, const Ipopt::Number*, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    result_->x.assign(x, x + n);
    result_->z_lower.assign(z_l, z_l + n);
    result_->z_upper.assign(z_u, z_u + n);
    result_->lambda.assign(lambda, lambda + m);
    result_->objective = obj_value;
  }

 private:
  template <typename F>
  bool Guard(F&& f) {
    if (error_) return false;  // after a throw, every evaluation fails until IPOPT gives up
    try {
      return f();
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
  }

  static bool AllFinite(const double* v, int n) {
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(v[i])) return false;
    }
    return true;
  }

  const NlpProblem* p_;
  NlpResult* result_;
  std::exception_ptr error_;
};

void CheckProblem(const NlpProblem& p, bool exact_hessian) {
  // A malformed problem is the caller's bug: logic_error (exit 1), not invalid_argument (bad input, exit 2).
  const auto fail = [](const std::string& what) { throw std::logic_error("SolveNlp: " + what); };
  const auto n = static_cast<std::size_t>(p.num_variables);
  const auto m = static_cast<std::size_t>(p.num_constraints);
  if (p.num_variables < 1) fail("num_variables = " + std::to_string(p.num_variables) + ", must be >= 1");
  if (p.num_constraints < 0) fail("num_constraints = " + std::to_string(p.num_constraints) + ", must be >= 0");
  if (p.x_lower.size() != n || p.x_upper.size() != n || p.x_start.size() != n) {
    fail("x_lower, x_upper and x_start must have num_variables = " + std::to_string(n) + " entries");
  }
  if (p.g_lower.size() != m || p.g_upper.size() != m) {
    fail("g_lower and g_upper must have num_constraints = " + std::to_string(m) + " entries");
  }
  const bool any_warm = !p.z_lower_start.empty() || !p.z_upper_start.empty() || !p.lambda_start.empty();
  if (any_warm && (p.z_lower_start.size() != n || p.z_upper_start.size() != n || p.lambda_start.size() != m)) {
    fail("a warm start needs z_lower_start and z_upper_start of num_variables = " + std::to_string(n) +
         " entries and lambda_start of num_constraints = " + std::to_string(m) + " (or all three empty)");
  }
  const auto check_pairs = [&](const std::vector<int>& rows, const std::vector<int>& cols, std::size_t row_limit,
                               bool lower_triangle, const char* name) {
    if (rows.size() != cols.size()) fail(std::string(name) + " rows and cols differ in length");
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const bool in_range = rows[k] >= 0 && cols[k] >= 0 && static_cast<std::size_t>(rows[k]) < row_limit &&
                            static_cast<std::size_t>(cols[k]) < n;
      if (!in_range || (lower_triangle && rows[k] < cols[k])) {
        fail(std::string(name) + " entry " + std::to_string(k) + " = (" + std::to_string(rows[k]) + ", " +
             std::to_string(cols[k]) + ") is out of range" + (lower_triangle ? " or above the diagonal" : ""));
      }
    }
  };
  check_pairs(p.jacobian_rows, p.jacobian_cols, m, false, "jacobian");
  if (exact_hessian) check_pairs(p.hessian_rows, p.hessian_cols, n, true, "hessian");
  if (!p.objective || !p.gradient) fail("objective and gradient callbacks are required");
  if (m > 0 && (!p.constraints || (!p.jacobian_rows.empty() && !p.jacobian))) {
    fail("constraints and jacobian callbacks are required when num_constraints > 0");
  }
  if (exact_hessian && !p.hessian_rows.empty() && !p.hessian) {
    fail("hessian callback is required with exact_hessian");
  }
}

}  // namespace

void NlpOptions::Check(const FieldChecker& c) const {
  c.AtLeast("max_iterations", max_iterations, 0);
  c.Positive("tolerance", tolerance);
  c.Positive("mu_init", mu_init);
  c.Require(print_level >= 0 && print_level <= 12, "print_level", std::to_string(print_level), "must be in [0, 12]");
  c.AtLeast("mumps_mem_percent", mumps_mem_percent, 0);
  // -1 (scaling arrays from the caller) is left out: IPOPT never fills them.
  c.Require(mumps_scaling == -2 || (mumps_scaling >= 0 && mumps_scaling <= 8) || mumps_scaling == 77, "mumps_scaling",
            std::to_string(mumps_scaling), "must be -2, 0 .. 8 or 77 (MUMPS ICNTL(8))");
  c.Require(warm_start_push > 0.0 && warm_start_push <= 0.5, "warm_start_push", FieldChecker::Format(warm_start_push),
            "must be in (0, 0.5]");
}

void NlpOptions::Validate() const { ValidateByCheck("NlpOptions", *this); }

std::string ToString(NlpStatus status) {
  switch (status) {
    case NlpStatus::kSolved:
      return "solved";
    case NlpStatus::kAcceptable:
      return "acceptable";
    case NlpStatus::kFailed:
      return "failed";
  }
  return "unknown";
}

namespace {

// What must match for a solve to reuse the previous one's application.
struct StructureKey {
  int n{0}, m{0};
  std::vector<int> jacobian_rows, jacobian_cols, hessian_rows, hessian_cols;
  int max_iterations{0}, print_level{0}, mumps_mem_percent{0}, mumps_scaling{0};
  double tolerance{0.0}, mu_init{0.0};
  bool exact_hessian{true};
  bool operator==(const StructureKey&) const = default;
};

StructureKey KeyOf(const NlpProblem& p, const NlpOptions& o) {
  return {p.num_variables, p.num_constraints, p.jacobian_rows, p.jacobian_cols,
          o.exact_hessian ? p.hessian_rows : std::vector<int>{}, o.exact_hessian ? p.hessian_cols : std::vector<int>{},
          o.max_iterations, o.print_level, o.mumps_mem_percent, o.mumps_scaling, o.tolerance, o.mu_init,
          o.exact_hessian};
}

struct Session {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<ProblemTnlp> tnlp;
  StructureKey key;
};

// IPOPT's OptionsList setters return false for an unknown name or a value
// out of range.
void RequireOption(bool accepted, const std::string& what) {
  if (!accepted) throw std::runtime_error("SolveNlp: IPOPT OptionsList rejected " + what);
}

Ipopt::SmartPtr<Ipopt::IpoptApplication> NewApplication(const NlpOptions& options) {
  // IPOPT 3.11 declares the factory as a global extern "C" function.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  if (Ipopt::IsNull(app)) throw std::runtime_error("SolveNlp: IpoptApplicationFactory returned null");
  const Ipopt::SmartPtr<Ipopt::OptionsList> opts = app->Options();
  const auto set = RequireOption;
  // Options before Initialize: it applies print_level to the console journal.
  set(opts->SetIntegerValue("print_level", options.print_level), "print_level");
  set(opts->SetStringValue("sb", "yes"), "sb = yes");
  set(opts->SetIntegerValue("max_iter", options.max_iterations), "max_iter");
  set(opts->SetNumericValue("tol", options.tolerance), "tol");
  set(opts->SetStringValue("linear_solver", "mumps"), "linear_solver = mumps");  // the only one built in
  set(opts->SetIntegerValue("mumps_mem_percent", options.mumps_mem_percent), "mumps_mem_percent");
  set(opts->SetStringValue("hessian_approximation", options.exact_hessian ? "exact" : "limited-memory"),
      "hessian_approximation");
  set(opts->SetNumericValue("mu_init", options.mu_init), "mu_init");
  set(opts->SetIntegerValue("mumps_scaling", options.mumps_scaling), "mumps_scaling");

  // Initialize() would read ./ipopt.opt; an empty stream reads nothing.
  std::istringstream no_option_file;
  const Ipopt::ApplicationReturnStatus init = app->Initialize(no_option_file);
  if (init != Ipopt::Solve_Succeeded) {
    throw std::runtime_error(std::string("SolveNlp: IpoptApplication::Initialize failed with ") + StatusName(init));
  }
  return app;
}

void SetWarmStartOptions(Ipopt::IpoptApplication& app, bool warm, double push) {
  const Ipopt::SmartPtr<Ipopt::OptionsList> opts = app.Options();
  const auto set = RequireOption;
  set(opts->SetStringValue("warm_start_init_point", warm ? "yes" : "no"), "warm_start_init_point");
  for (const char* name : {"warm_start_bound_push", "warm_start_bound_frac", "warm_start_slack_bound_push",
                           "warm_start_slack_bound_frac", "warm_start_mult_bound_push"}) {
    set(opts->SetNumericValue(name, push), name);
  }
}

}  // namespace

NlpResult SolveNlp(const NlpProblem& problem, const NlpOptions& options) {
  options.Validate();
  CheckProblem(problem, options.exact_hessian);
  // MUMPS (inside IPOPT) is not thread-safe: one solve at a time per process.
  const std::lock_guard<std::mutex> lock(SolverMutex(SolverLibrary::kIpopt));

  NlpResult result;
  result.x = problem.x_start;
  result.objective = std::numeric_limits<double>::quiet_NaN();

  // IPOPT's set-up (options, the algorithm's objects, MUMPS's instance and
  // its analysis) costs more than a small solve: a problem of the same
  // structure and options as the previous one is solved again by the same
  // application (ReOptimizeTNLP), as an SCA loop's rounds are.
  static Session session;
  const StructureKey key = KeyOf(problem, options);
  Ipopt::ApplicationReturnStatus status;
  try {
    const bool reuse = Ipopt::IsValid(session.app) && session.key == key;
    if (!reuse) {
      session = Session{};
      session.app = NewApplication(options);
    }
    // Set for every solve, so that a re-solve never inherits the previous
    // one's choice. IPOPT reads them at each (Re)OptimizeTNLP: its default
    // iterate initializer hands over to the warm-start one when asked.
    SetWarmStartOptions(*session.app, WarmStart(problem), options.warm_start_push);
    if (reuse) {
      session.tnlp->Reset(problem, result);
      status = session.app->ReOptimizeTNLP(Ipopt::GetRawPtr(session.tnlp));
    } else {
      session.tnlp = new ProblemTnlp(problem, result);
      status = session.app->OptimizeTNLP(Ipopt::GetRawPtr(session.tnlp));
      session.key = key;
    }
  } catch (...) {
    session = Session{};  // never re-solve with an application that threw
    throw;
  }
  const Ipopt::SmartPtr<Ipopt::IpoptApplication> app = session.app;
  const std::exception_ptr error = session.tnlp->error();
  // After a callback threw or IPOPT failed, start the next solve afresh.
  if (error || (status != Ipopt::Solve_Succeeded && status != Ipopt::Solved_To_Acceptable_Level)) session = Session{};
  if (error) std::rethrow_exception(error);

  result.ipopt_status = StatusName(status);
  result.status = status == Ipopt::Solve_Succeeded              ? NlpStatus::kSolved
                  : status == Ipopt::Solved_To_Acceptable_Level ? NlpStatus::kAcceptable
                                                                : NlpStatus::kFailed;
  // Statistics() is null when the solve never started (e.g. a bad problem).
  const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
  if (Ipopt::IsValid(stats)) result.iterations = stats->IterationCount();
  return result;
}

}  // namespace uavsec
