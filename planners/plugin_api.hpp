#pragma once
/// @file
/// The planner plugin ABI (docs/planners.md). A plugin is a shared library
/// that exports one C-linkage function,
///
///   extern "C" const UavsecPluginV1* uavsec_plugin_v1(void);
///
/// returning a pointer to a static description of one planner. The planner
/// itself is a C++ class derived from uavsec::Planner, so the plugin must be
/// built with the same compiler and standard library as uavsec (C++ objects
/// cross the boundary); the ABI version guards the struct layout.

#include "planners/planner.hpp"

#define UAVSEC_PLUGIN_ABI_VERSION 3  // 2: PlannerIteration's block statuses are BlockStatus; 3: Start takes a World
#define UAVSEC_PLUGIN_ENTRY_SYMBOL "uavsec_plugin_v1"

extern "C" {

struct UavsecPluginV1 {
  int abi_version;          ///< UAVSEC_PLUGIN_ABI_VERSION of the headers it was built with
  const char* name;         ///< the planner's name for --planner
  const char* description;  ///< one line for --list
  /// A new planner; may throw std::exception (e.g. for a bad option).
  uavsec::Planner* (*create)(const uavsec::PlannerOptions* options);
  /// Deletes what create returned (inside the plugin: its own allocator).
  void (*destroy)(uavsec::Planner* planner);
};

typedef const UavsecPluginV1* (*UavsecPluginEntry)(void);

}  // extern "C"
