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
/// Ctrl-C (KeyboardInterrupt) or SystemExit raised in a Python planner ends
/// the whole call, not only that planner's run: the planner's later calls
/// fail at once, and the call re-raises it when the C++ returns. `work`
/// releases the GIL itself; this is called with the GIL held.
void ResetInterrupt();
/// Raises the KeyboardInterrupt or SystemExit a Python planner met, if any.
void RaiseIfInterrupted();
template <typename Work>
auto RunInterruptible(Work&& work) {
  ResetInterrupt();
  try {
    auto result = work();
    RaiseIfInterrupted();
    return result;
  } catch (const py::error_already_set&) {
    throw;
  } catch (...) {
    RaiseIfInterrupted();  // a failure caused by the interrupt is the interrupt
    throw;
  }
}

/// A planner that commands `plan`'s rows (an offline plan, flown).
std::unique_ptr<Planner> MakeReplayPlanner(Plan plan, std::string name = "plan");

}  // namespace uavsec::python
