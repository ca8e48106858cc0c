#pragma once
/// @file
/// `uavsec compare`: several planners flown through the engine on one
/// scenario, side by side, with the SEE ceiling as the yardstick
/// (docs/outputs.md, "compare"). Planners run one after the other; each
/// planner's own `run` outputs go into a subfolder named after it.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "models/see_bound.hpp"
#include "planners/planner.hpp"
#include "sim/engine.hpp"

namespace uavsec {

/// One planner to compare, already constructed (built-in or plugin).
struct CompareEntry {
  std::unique_ptr<Planner> planner;
  PlannerOptions options;   ///< as given, for the record
  std::string plugin_path;  ///< empty for a built-in planner
};

struct ComparedPlanner {
  std::string name;
  PlannerOptions options;
  std::string plugin_path;
  RunResult run;
  double path_length_m{0.0};  ///< sum |q[n] - q[n-1]| of the commanded plan
};

struct Comparison {
  SeeCeiling ceiling;
  std::vector<ComparedPlanner> planners;
  bool all_ok() const;
};

/// Flies every entry through one engine. A planner that fails is recorded
/// (run.ok() false, run.status and run.error say why) and the others still run.
/// @param progress called with the planner's name before it starts.
Comparison RunComparison(const World& world, std::vector<CompareEntry>& entries, const EngineOptions& engine,
                         const std::function<void(const std::string&)>& progress = {});

/// compare.csv: one row per planner (columns in docs/outputs.md).
std::string ComparisonCsv(const Comparison& comparison);

/// Writes DIR/<planner>/ (the `run` outputs plus iterations.csv), then
/// DIR/compare.csv and DIR/compare.json, each file atomically.
/// @throws std::runtime_error if a folder or file cannot be written.
void WriteComparison(const std::string& dir, const Comparison& comparison, const Scenario& scenario,
                     const std::string& scenario_source, const EngineOptions& engine);

}  // namespace uavsec
