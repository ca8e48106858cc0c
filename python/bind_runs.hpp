#pragma once
/// @file
/// The planner a Python call names, and a run's results as Python sees
/// them: shared by bind_runs.cpp (plan, fly, compare) and bind_batch.cpp
/// (montecarlo, sweep).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "planners/planner.hpp"
#include "python/bind_common.hpp"
#include "sim/engine.hpp"

namespace uavsec::python {

struct MadePlanner {
  std::unique_ptr<Planner> planner;
  std::string name;
  PlannerOptions options;  ///< as --option would give them, for the record
  bool python{false};      ///< a Python planner
};

/// `spec`: a registered planner's name with `options` (a dict; values
/// str, numbers, bool, a path, or a uavsec.Plan for init), or a Python
/// planner (no options). The seed goes to a built-in planner.
/// @throws InputError / std::invalid_argument (ValueError) for bad input
MadePlanner MakeAnyPlanner(const PyScenario& s, const py::handle& spec, const py::handle& options, std::uint64_t seed);

/// @throws InputError (ValueError) if `name` is in `names` already, as the
/// CLI refuses a planner listed twice (`call`: "compare", "montecarlo", ...).
void RequireNewName(const std::vector<std::string>& names, const std::string& name, const std::string& call);

/// A run as uavsec run writes it: commanded and flown plans, slots.csv and
/// iterations.csv as text (uavsec/__init__.py makes them columns), summary.json.
py::dict RunToPython(const RunResult& r, const PyScenario& s, const MadePlanner& made, const EngineOptions& engine);

}  // namespace uavsec::python
