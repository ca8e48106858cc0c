#pragma once
/// @file
/// Planners written in Python (subclasses of uavsec.Planner, or any object
/// with `start(scenario)` and `command(observation)`), flown by the engine
/// like the built-in ones; and the replay of a given plan (fly()).

#include <memory>
#include <string>

#include "planners/planner.hpp"
#include "python/bind_common.hpp"

namespace uavsec::python {

/// Whether `obj` is a Python planner (it has start and command).
bool IsPythonPlanner(const py::handle& obj);
/// The planner's name: its `name` attribute, else its class's name.
std::string PythonPlannerName(const py::handle& obj);
/// A C++ planner that calls `obj` (taking the GIL for each call; the
/// object must outlive it: the caller's arguments hold it). Call with the
/// GIL held or not.
std::unique_ptr<Planner> MakePythonPlanner(py::handle obj);
/// A planner that commands `plan`'s rows (an offline plan, flown).
std::unique_ptr<Planner> MakeReplayPlanner(Plan plan, std::string name = "plan");

}  // namespace uavsec::python
