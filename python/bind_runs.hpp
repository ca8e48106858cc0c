#pragma once
/// @file
/// The planner a Python call names, and a run's results as Python sees
/// them: shared by bind_runs.cpp (plan, fly, compare) and bind_batch.cpp
/// (montecarlo, sweep).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planners/planner.hpp"
#include "python/bind_common.hpp"
#include "sim/engine.hpp"

namespace uavsec::python {

struct MadePlanner {
  std::unique_ptr<Planner> planner;
  std::string name;
  PlannerOptions options;     ///< as --option would give them, for the record ("init" a path or "<uavsec.Plan>")
  std::optional<Plan> init;   ///< init= given as a uavsec.Plan (its times filled)
  py::handle object;          ///< a Python planner's object (kept alive by the caller's arguments), else null
  bool python() const { return static_cast<bool>(object); }
};

/// `spec`: a registered planner's name with `options` (a dict; values
/// str, numbers, bool, a path, or a uavsec.Plan for init), or a Python
/// planner (no options). The seed goes to a built-in planner.
/// @throws InputError / std::invalid_argument (ValueError) for bad input
MadePlanner MakeAnyPlanner(const PyScenario& s, const py::handle& spec, const py::handle& options, std::uint64_t seed);

/// The planners= list of compare, montecarlo and sweep (`call`) with their
/// options= ({name: {key: value}}), each planner made once, so that bad
/// input is found before any run: an unknown name or option, a planner
/// listed twice (as the CLI refuses it), options for a planner not listed.
std::vector<MadePlanner> MakePlannerList(const PyScenario& s, const py::list& planners, const py::object& options,
                                         std::uint64_t seed, const std::string& call);

/// A run as uavsec run writes it: commanded and flown plans, slots.csv and
/// iterations.csv as text (uavsec/__init__.py makes them columns), summary.json.
py::dict RunToPython(const RunResult& r, const PyScenario& s, const MadePlanner& made, const EngineOptions& engine);

}  // namespace uavsec::python
