#pragma once
/// @file
/// What the binding's units share (issue 18, docs/python.md): the Python
/// view of a scenario, plan conversions between numpy and uavsec::Plan, and
/// the one place where C++ exceptions become Python ones.
///
/// GIL rules: every function here is called with the GIL held. A long call
/// (evaluate, plan, fly, compare, montecarlo, sweep) releases it around the
/// C++ work; a Python planner takes it back for each of its calls
/// (bind_planner.cpp).

#include <memory>
#include <string>

#include <pybind11/pybind11.h>

#include "models/plan.hpp"
#include "models/scenario.hpp"
#include "models/world.hpp"

namespace uavsec::python {

namespace py = pybind11;

/// A scenario as Python holds it: never changed after it is made
/// (Scenario.replace returns a new one), its world (the map, a map file
/// read) built on first use and then shared by every call.
class PyScenario {
 public:
  PyScenario(Scenario scenario, std::string source);
  /// A scenario whose world is already built (a Python planner's start).
  PyScenario(const World& world, std::string source);
  const Scenario& scenario() const { return scenario_; }
  /// The file it came from, "<built-in paper scenario>", or how it was
  /// made ("Scenario.from_dict"), with the keys replace() changed.
  const std::string& source() const { return source_; }
  /// Builds the world once. Call with the GIL held.
  /// @throws InputError (a map file that cannot be read)
  const World& world() const;

 private:
  Scenario scenario_;
  std::string source_;
  mutable std::shared_ptr<const World> world_;
};

/// Plan rows 0..N from numpy: `q` (N+1) x 3, `phi` (N+1) x 3, `w` N x K
/// complex (slot n's beam in row n - 1; row 0 has no beam and gets zeros),
/// `t` N+1 times or None (then NaN: filled with n dt by WithTimes).
/// @throws std::invalid_argument (ValueError) naming the array whose shape is wrong
Plan PlanFromArrays(const py::object& q, const py::object& phi, const py::object& w, const py::object& t);
/// A plan whose times are not given gets n dt of `scenario`.
Plan WithTimes(Plan plan, const Scenario& scenario);

/// Registers the exception types (uavsec.InvalidPlanError, uavsec.PlannerError)
/// and the translation of the C++ ones: InputError and
/// std::invalid_argument -> ValueError, PlannerError -> uavsec.PlannerError
/// (a RuntimeError), other std::exception -> RuntimeError.
void BindErrors(py::module_& m);
/// Raises uavsec.InvalidPlanError (a ValueError) with `message` followed by
/// every violation, one per line as the CLI prints them, and the list of
/// violations as dicts (row, constraint, detail) in its `violations`.
[[noreturn]] void ThrowInvalidPlan(const std::string& message, const std::vector<PlanViolation>& violations);

/// json.loads(text): numbers exactly as the CLI's JSON files have them.
py::object LoadsJson(const std::string& text);

void BindScenario(py::module_& m);
void BindPlan(py::module_& m);
void BindRuns(py::module_& m);     // evaluate, plan, fly, compare
void BindPlanner(py::module_& m);  // Python planners
void BindBatch(py::module_& m);    // montecarlo, sweep

}  // namespace uavsec::python
