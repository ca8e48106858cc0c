#pragma once
/// @file
/// Human-readable evaluation report for the terminal.

#include <ostream>

#include "models/scenario.hpp"
#include "sim/drivers/compare.hpp"
#include "sim/evaluator.hpp"

namespace uavsec {

/// Per-slot table then totals and the bound-vs-worst-case finding.
void PrintEvaluationTable(std::ostream& os, const Evaluation& evaluation, const Scenario& scenario);

/// compare's table: one row per planner, SEE by bound and worst case and as
/// a fraction of the ceiling, secrecy, energy by kind, path length, flown
/// SEE, AO iterations and wall time.
void PrintComparisonTable(std::ostream& os, const Comparison& comparison);

}  // namespace uavsec
