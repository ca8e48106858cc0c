#include "python/bind_common.hpp"

#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include <pybind11/numpy.h>

#include "planners/planner.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/map_io.hpp"

namespace uavsec::python {
namespace {

// The exception types, made once by BindErrors and alive as long as the
// module (held by a handle, never released: a static py::object would be
// destroyed after the interpreter).
py::handle g_invalid_plan_error;
py::handle g_planner_error;

std::string Shape(const py::buffer_info& b) {
  std::string s = "(";
  for (std::size_t i = 0; i < b.shape.size(); ++i) s += (i ? ", " : "") + std::to_string(b.shape[i]);
  return s + (b.shape.size() == 1 ? ",)" : ")");
}

}  // namespace

PyScenario::PyScenario(Scenario scenario, std::string source)
    : scenario_(std::move(scenario)), source_(std::move(source)) {}

PyScenario::PyScenario(const World& world, std::string source)
    : scenario_(world.scenario()), source_(std::move(source)), world_(std::make_shared<const World>(world)) {}

const World& PyScenario::world() const {
  if (!world_) world_ = std::make_shared<const World>(LoadWorld(scenario_));
  return *world_;
}

Plan PlanFromArrays(const py::object& q_in, const py::object& phi_in, const py::object& w_in, const py::object& t_in) {
  using Real = py::array_t<double, py::array::c_style | py::array::forcecast>;
  using Complex = py::array_t<std::complex<double>, py::array::c_style | py::array::forcecast>;
  const Real q = Real::ensure(q_in), phi = Real::ensure(phi_in);
  const Complex w = Complex::ensure(w_in);
  if (!q) throw std::invalid_argument("Plan: q must be an array of numbers, (N+1) x 3");
  if (!phi) throw std::invalid_argument("Plan: phi must be an array of numbers, (N+1) x 3");
  if (!w) throw std::invalid_argument("Plan: w must be an array of complex numbers, N x K");
  const py::buffer_info qb = q.request(), pb = phi.request(), wb = w.request();
  if (qb.ndim != 2 || qb.shape[1] != 3 || qb.shape[0] < 2) {
    throw std::invalid_argument("Plan: q must be (N+1) x 3 with N >= 1 (rows n = 0..N: x, y, z), got shape " + Shape(qb));
  }
  const py::ssize_t rows = qb.shape[0];
  if (pb.ndim != 2 || pb.shape[0] != rows || pb.shape[1] != 3) {
    throw std::invalid_argument("Plan: phi must be (N+1) x 3 = (" + std::to_string(rows) +
                                ", 3) like q (rows n = 0..N: phi_x, phi_y, phi_z), got shape " + Shape(pb));
  }
  if (wb.ndim != 2 || wb.shape[0] != rows - 1 || wb.shape[1] < 1) {
    throw std::invalid_argument("Plan: w must be N x K = (" + std::to_string(rows - 1) +
                                ", K): slot n's beam in row n - 1, K >= 1 elements, got shape " + Shape(wb));
  }
  std::vector<double> times(static_cast<std::size_t>(rows), std::nan(""));
  if (!t_in.is_none()) {
    const Real t = Real::ensure(t_in);
    if (!t) throw std::invalid_argument("Plan: t must be an array of numbers, N+1 times (or None: n dt)");
    const py::buffer_info tb = t.request();
    if (tb.ndim != 1 || tb.shape[0] != rows) {
      throw std::invalid_argument("Plan: t must have N+1 = " + std::to_string(rows) + " entries like q's rows, got shape " +
                                  Shape(tb));
    }
    for (py::ssize_t n = 0; n < rows; ++n) {
      times[n] = t.at(n);
      // NaN stands for "not given" (n dt later): a time given must be a number.
      if (!std::isfinite(times[n])) {
        throw std::invalid_argument("Plan: t[" + std::to_string(n) + "] = " + std::to_string(times[n]) +
                                    ": times must be finite (or t=None: n dt)");
      }
    }
  }
  const py::ssize_t k = wb.shape[1];
  Plan plan;
  plan.rows.resize(static_cast<std::size_t>(rows));
  for (py::ssize_t n = 0; n < rows; ++n) {
    PlanRow& r = plan.rows[n];
    r.t_s = times[n];
    r.q_m = {q.at(n, 0), q.at(n, 1), q.at(n, 2)};
    r.phi_rad = {phi.at(n, 0), phi.at(n, 1), phi.at(n, 2)};
    r.w = Eigen::VectorXcd::Zero(k);
    if (n > 0) {
      for (py::ssize_t e = 0; e < k; ++e) r.w[e] = w.at(n - 1, e);
    }
  }
  return plan;
}

Plan WithTimes(Plan plan, const Scenario& scenario) {
  const double dt = scenario.dt_s();
  for (std::size_t n = 0; n < plan.rows.size(); ++n) {
    if (std::isnan(plan.rows[n].t_s)) plan.rows[n].t_s = static_cast<double>(n) * dt;
  }
  return plan;
}

void BindErrors(py::module_& m) {
  g_invalid_plan_error = PyErr_NewException("uavsec.InvalidPlanError", PyExc_ValueError, nullptr);
  g_planner_error = PyErr_NewException("uavsec.PlannerError", PyExc_RuntimeError, nullptr);
  if (!g_invalid_plan_error || !g_planner_error) throw py::error_already_set();
  m.attr("InvalidPlanError") = g_invalid_plan_error;
  m.attr("PlannerError") = g_planner_error;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const PlannerError& e) {
      PyErr_SetString(g_planner_error.ptr(), e.what());
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
    // std::invalid_argument -> ValueError and the rest -> RuntimeError are
    // pybind11's own translations.
  });
}

void ThrowInvalidPlan(const std::string& message, const std::vector<PlanViolation>& violations) {
  py::list list;
  for (const PlanViolation& v : violations) {
    py::dict d;
    d["row"] = v.row;
    d["constraint"] = v.constraint;
    d["detail"] = v.detail;
    list.append(d);
  }
  py::object error = py::reinterpret_borrow<py::object>(g_invalid_plan_error)(message + "\n" + FormatViolations(violations));
  error.attr("violations") = list;
  PyErr_SetObject(g_invalid_plan_error.ptr(), error.ptr());
  throw py::error_already_set();
}

py::object LoadsJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

}  // namespace uavsec::python

PYBIND11_MODULE(_core, m) {
  namespace up = uavsec::python;
  m.doc() = "uavsec's C++ core; import uavsec, not this module (docs/python.md)";
  m.attr("__version__") = UAVSEC_VERSION;
  up::BindErrors(m);
  up::BindScenario(m);
  up::BindPlan(m);
  up::BindRuns(m);
  up::BindPlanner(m);
  up::BindBatch(m);
}
