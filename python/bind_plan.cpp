// uavsec.Plan: numpy in and out, and the plan file (docs/outputs.md).

#include <cmath>
#include <complex>
#include <filesystem>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/stl/filesystem.h>

#include "python/bind_common.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/plan_csv.hpp"

namespace uavsec::python {
namespace {

py::array_t<double> RowsArray(const Plan& p, int which) {  // 0: q, 1: phi
  py::array_t<double> a({static_cast<py::ssize_t>(p.rows.size()), py::ssize_t{3}});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t n = 0; n < p.rows.size(); ++n) {
    const Eigen::Vector3d& x = which == 0 ? p.rows[n].q_m : p.rows[n].phi_rad;
    for (int i = 0; i < 3; ++i) v(n, i) = x[i];
  }
  return a;
}

py::array_t<std::complex<double>> BeamArray(const Plan& p) {
  const py::ssize_t k = p.rows.empty() ? 0 : p.rows.back().w.size();
  py::array_t<std::complex<double>> a({static_cast<py::ssize_t>(p.rows.size()) - 1, k});
  auto v = a.mutable_unchecked<2>();
  for (std::size_t n = 1; n < p.rows.size(); ++n) {
    for (py::ssize_t e = 0; e < k; ++e) v(n - 1, e) = p.rows[n].w[e];
  }
  return a;
}

Plan ReadPlan(const std::filesystem::path& path, const py::object& scenario) {
  if (scenario.is_none()) return ReadPlanCsv(path.string());
  const Scenario& s = scenario.cast<const PyScenario&>().scenario();
  return ReadPlanCsv(path.string(), s.num_ma_elements(), s.mission.num_slots);
}

std::string PlanText(const Plan& plan, const py::object& scenario) {
  if (scenario.is_none()) {
    for (const PlanRow& r : plan.rows) {
      if (std::isnan(r.t_s)) {
        throw std::invalid_argument("Plan.to_csv: the plan has no times (t=None): give the scenario, "
                                    "plan.to_csv(path, scenario), for t = n dt");
      }
    }
    return FormatPlanCsv(plan);
  }
  const Scenario& s = scenario.cast<const PyScenario&>().scenario();
  const PlanOrigin origin = PlanOriginOf(s);
  return FormatPlanCsv(WithTimes(plan, s), &origin);
}

}  // namespace

void BindPlan(py::module_& m) {
  py::class_<Plan>(m, "Plan", R"(A mission plan: rows n = 0..N of the plan file (docs/outputs.md).

  Plan(q, phi, w, t=None)
q: (N+1) x 3 positions [m], phi: (N+1) x 3 panel angles [rad],
w: N x K complex beams (slot n's in row n - 1; row 0 has none),
t: N+1 times [s], or None for n dt of the scenario it is used with.
The arrays are copied in; .q, .phi, .w, .t return copies.)")
      .def(py::init(&PlanFromArrays), py::arg("q"), py::arg("phi"), py::arg("w"), py::arg("t") = py::none())
      .def_property_readonly("q", [](const Plan& p) { return RowsArray(p, 0); }, "(N+1) x 3 positions [m]")
      .def_property_readonly("phi", [](const Plan& p) { return RowsArray(p, 1); }, "(N+1) x 3 angles [rad]")
      .def_property_readonly("w", &BeamArray, "N x K complex beams, slot n's in row n - 1")
      .def_property_readonly("t",
                             [](const Plan& p) -> py::object {
                               py::array_t<double> a(static_cast<py::ssize_t>(p.rows.size()));
                               auto v = a.mutable_unchecked<1>();
                               bool any = false;
                               for (std::size_t n = 0; n < p.rows.size(); ++n) {
                                 v(n) = p.rows[n].t_s;
                                 any = any || !std::isnan(p.rows[n].t_s);
                               }
                               if (!any) return py::none();
                               return a;
                             },
                             "N+1 times [s], or None if not given")
      .def_property_readonly("num_slots", &Plan::num_slots)
      .def_property_readonly("num_elements",
                             [](const Plan& p) { return p.rows.empty() ? 0 : static_cast<int>(p.rows.back().w.size()); })
      .def_static("from_csv", &ReadPlan, py::arg("path"), py::arg("scenario") = py::none(),
                  "Reads a plan file; with a scenario, its N and K are required (as uavsec eval reads it).")
      .def(
          "to_csv",
          [](const Plan& p, const std::filesystem::path& path, const py::object& scenario) {
            WriteFileAtomically(path.string(), PlanText(p, scenario));
          },
          py::arg("path"), py::arg("scenario") = py::none(),
          "Writes the plan file atomically; with a scenario, its origin line first (as uavsec writes).")
      .def("to_csv_text", &PlanText, py::arg("scenario") = py::none(), "The plan file's text.")
      .def("__eq__",
           [](const Plan& a, const Plan& b) {
             if (a.rows.size() != b.rows.size()) return false;
             for (std::size_t n = 0; n < a.rows.size(); ++n) {
               const PlanRow &x = a.rows[n], &y = b.rows[n];
               const bool same_t = x.t_s == y.t_s || (std::isnan(x.t_s) && std::isnan(y.t_s));
               if (!same_t || x.q_m != y.q_m || x.phi_rad != y.phi_rad || (n > 0 && x.w != y.w)) return false;
             }
             return true;
           })
      .def("__repr__", [](const Plan& p) {
        return "<uavsec.Plan: " + std::to_string(p.num_slots()) + " slots, " +
               std::to_string(p.rows.empty() ? 0 : p.rows.back().w.size()) + " beam elements>";
      });
}

}  // namespace uavsec::python
