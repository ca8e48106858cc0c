#pragma once
/// @file
/// Loads a planner plugin (planners/plugin_api.hpp) with dlopen.

#include <memory>
#include <string>

#include "planners/planner.hpp"

namespace uavsec {

struct PluginInfo {
  std::string name;
  std::string description;
};

/// Opens `path` and reads its description.
/// @throws InputError if the file cannot be loaded, does not export
/// uavsec_plugin_v1, or was built for another plugin ABI.
PluginInfo InspectPlugin(const std::string& path);

/// A planner from the plugin at `path`, which must provide `name`. The
/// library stays loaded as long as the planner lives.
/// @throws InputError for load problems or a name mismatch; PlannerError if
/// the plugin's create() throws.
std::unique_ptr<Planner> LoadPluginPlanner(const std::string& path, const std::string& name,
                                           const PlannerOptions& options);

}  // namespace uavsec
