#pragma once
/// @file
/// The terminal tables of eval, compare and montecarlo. Each column is
/// explained under its table in the words of the CSV/JSON it comes from;
/// without `wide` only the essential columns are shown, so that a line fits
/// 100 characters. Two worst cases, two names: "worst case (per slot)" is
/// the eve at its disk's worst point in every slot (eval, compare), "worst
/// trial" the worst of Monte Carlo's sampled static eves.

#include <ostream>
#include <vector>

#include "models/scenario.hpp"
#include "sim/drivers/compare.hpp"
#include "sim/evaluator.hpp"
#include "sim/monte_carlo.hpp"

namespace uavsec {

/// Per-slot table then totals and whether the bound held.
void PrintEvaluationTable(std::ostream& os, const Evaluation& evaluation, const Scenario& scenario, bool wide);

/// compare's table: one row per planner, SEE by bound and worst case and as
/// a share of the ceiling, secrecy, energy, AO iterations and planning time
/// (with `wide`: energy by kind, path length, flown SEE too).
void PrintComparisonTable(std::ostream& os, const Comparison& comparison, bool wide);

/// montecarlo's table: per planner, SEE statistics over the trials.
void PrintMonteCarloTable(std::ostream& os, const std::vector<PlannerStatistics>& stats, bool wide);

}  // namespace uavsec
