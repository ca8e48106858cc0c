#pragma once
/// @file
/// Machine-readable evaluation output (schema: docs/outputs.md).

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "models/scenario.hpp"
#include "sim/evaluator.hpp"
#include "sim/io/scenario_yaml.hpp"

namespace uavsec {

/// The scenario as JSON, same layout and key names as the YAML schema.
nlohmann::json ScenarioToJson(const Scenario& scenario);

/// One obstacle (ForEachObstacleList) as a JSON object, {"height_m": h, ...}.
nlohmann::json ObstacleJson(const ObstacleFields& fields);

/// Per-slot metrics, totals, validity and violations. NaN (worst case
/// skipped) is written as null.
nlohmann::json EvaluationToJson(const Evaluation& evaluation);

/// {"uavsec_version", "scenario_source", "plan_file", "scenario", evaluation...}
/// written atomically with 2-space indentation.
void WriteEvaluationJson(const std::string& path, const Evaluation& evaluation, const Scenario& scenario,
                         const std::string& scenario_source, const std::string& plan_file);

}  // namespace uavsec
