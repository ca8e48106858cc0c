#pragma once
/// @file
/// `uavsec run` outputs (docs/outputs.md): plan.csv (commanded, plan-file
/// convention), flown.csv (states reached, same columns), slots.csv
/// (per-slot metrics, planned and flown) and summary.json. Each file is
/// written atomically; a failed run still writes what it completed.

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "models/scenario.hpp"
#include "planners/planner.hpp"
#include "sim/engine.hpp"

namespace uavsec {

struct RunDescription {
  std::string scenario_source;
  std::string planner_name;
  PlannerOptions planner_options;
  std::string plugin_path;  ///< empty for a built-in planner
  EngineOptions engine;
};

/// slots.csv's text: one row per completed slot, planned and flown.
std::string SlotsCsv(const RunResult& result, double dt);
/// iterations.csv's text: one row per AO iteration (what the compare
/// figures plot); only the header for a planner without iterations.
std::string IterationsCsv(const RunResult& result);
/// summary.json's contents.
nlohmann::json RunSummaryJson(const RunResult& result, const Scenario& scenario, const RunDescription& description);

/// Creates `dir` if needed and writes the four files.
/// @throws std::runtime_error if the folder cannot be made or a file written.
void WriteRunOutputs(const std::string& dir, const RunResult& result, const Scenario& scenario,
                     const RunDescription& description);

}  // namespace uavsec
