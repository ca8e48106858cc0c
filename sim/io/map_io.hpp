#pragma once
/// @file
/// OctoMap files for the environment (issue 6): read a scenario's
/// `environment.map_file` (.bt binary or .ot full OcTree), build the
/// scenario's Environment, and write a built map for OctoMap's viewers
/// (`uavsec map`).

#include <memory>
#include <string>

#include "models/environment.hpp"
#include "models/scenario.hpp"

namespace uavsec {

/// The scenario's environment with its map file (if any) merged in.
/// @throws InputError if the map file is missing, unreadable, corrupt or not
/// an occupancy OcTree (naming the file and what is wrong).
std::unique_ptr<Environment> BuildEnvironment(const Scenario& scenario);

/// Writes the map as an OctoMap binary tree (.bt), atomically.
/// @throws std::runtime_error if it cannot be written.
void WriteMapFile(const std::string& path, const Environment& environment);

}  // namespace uavsec
