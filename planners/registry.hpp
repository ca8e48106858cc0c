#pragma once
/// @file
/// The explicit table of built-in planners, sorted by name (Drake's
/// simulator_config_functions style: no self-registration, which the linker
/// can drop from static libraries). The CLI's --list reads the same table.

#include <memory>
#include <span>
#include <string_view>

#include "planners/planner.hpp"

namespace uavsec {

struct PlannerEntry {
  std::string_view name;
  std::string_view description;
  std::unique_ptr<Planner> (*make)(const PlannerOptions& options);
};

/// Every built-in planner, sorted by name.
std::span<const PlannerEntry> BuiltInPlanners();

/// @throws std::invalid_argument for an unknown name, listing the valid
/// ones, or for options the planner rejects (naming the planner).
std::unique_ptr<Planner> MakeBuiltInPlanner(std::string_view name, const PlannerOptions& options = {});

}  // namespace uavsec
