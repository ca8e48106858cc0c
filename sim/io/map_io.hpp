#pragma once
/// @file
/// OctoMap files for the environment (issue 6): read a scenario's
/// `environment.map_file` (.bt binary or .ot full OcTree) to make its world,
/// and write a built map for OctoMap's viewers (`uavsec map`).

#include <memory>
#include <string>

#include "models/environment.hpp"
#include "models/scenario.hpp"
#include "models/world.hpp"

namespace uavsec {

/// The scenario's world (models/world.hpp): its map file (if any) read and
/// handed to MakeWorld, which merges it with the boxes and cylinders.
/// @throws InputError if the map file is missing, unreadable, corrupt or not
/// an occupancy OcTree (naming the file and what is wrong), or the solids'
/// map would not fit in the memory available (CheckMapFits);
/// std::invalid_argument if the scenario breaks a rule.
World LoadWorld(Scenario scenario);

/// As above against `budget_bytes` instead of the memory available: the
/// solids' voxels, and then a map file's occupied leaves expanded to the
/// scenario's resolution (an upper bound), are refused above it before
/// anything is built.
World LoadWorld(Scenario scenario, double budget_bytes);

/// Refuses a map that would not fit: the boxes' and cylinders' voxels
/// (EnvironmentParams::EstimatedVoxels) at kMapBytesPerVoxel against
/// `budget_bytes`, before anything is built, naming the estimate and what to
/// change. LoadWorld calls it with AvailableMemoryBytes().
/// @throws InputError
void CheckMapFits(const EnvironmentParams& environment, double budget_bytes);

/// The memory this process can still get now, in bytes: the machine's
/// (/proc/meminfo's MemAvailable; else the physical memory), or less if the
/// process's cgroup (and those above it) has a memory limit
/// (memory.max - memory.current, cgroup v2).
double AvailableMemoryBytes();

/// Writes the map as an OctoMap binary tree (.bt), atomically.
/// @throws std::runtime_error if it cannot be written.
void WriteMapFile(const std::string& path, const Environment& environment);

}  // namespace uavsec
