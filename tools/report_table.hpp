#pragma once
/// @file
/// Human-readable evaluation report for the terminal.

#include <ostream>

#include "models/scenario.hpp"
#include "sim/evaluator.hpp"

namespace uavsec {

/// Per-slot table then totals and the bound-vs-worst-case finding.
void PrintEvaluationTable(std::ostream& os, const Evaluation& evaluation, const Scenario& scenario);

}  // namespace uavsec
