#pragma once
/// @file
/// Builds the planner a command line names: built-in (planners/registry.hpp)
/// or from a plugin, with the options that need file I/O resolved here
/// rather than in the planners layer: `init=PLAN.csv` (the AO planners'
/// initial plan) is read and checked against the scenario.

#include <memory>
#include <string>

#include "models/world.hpp"
#include "planners/planner.hpp"

namespace uavsec {

/// @throws InputError for an unknown planner, a bad option, an unreadable
/// or invalid init plan, or `init` given to a planner that does not take it.
std::unique_ptr<Planner> MakePlanner(const std::string& name, PlannerOptions options, const std::string& plugin_path,
                                     const World& world);

/// Hands `plan` (`what` names it in messages: "init plan a.csv") to a
/// planner that starts from one, after checking it against `world`.
/// @throws InputError if the planner takes no initial plan or the plan
/// violates the scenario's constraints (every violation listed).
void SetCheckedInitialPlan(Planner& planner, Plan plan, const World& world, const std::string& what);

}  // namespace uavsec
