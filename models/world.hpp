#pragma once
/// @file
/// The world a mission happens in: a validated scenario and the obstacle map
/// built from it, immutable and built once, by MakeWorld. Everything that
/// needs the map (the slot scorer, the plan and path checks, the keep-outs,
/// the planners, the engine, the evaluator) takes a World, so a map is never
/// rebuilt on a hot path and can never be stale: editing a scenario means
/// making a new world from it (a sweep over cities does exactly that).
/// Copies are cheap and share the scenario and the map, so threads may share
/// one world.

#include <memory>

#include "models/environment.hpp"
#include "models/scenario.hpp"

namespace octomap {
class OcTree;
}

namespace uavsec {

class World {
 public:
  const Scenario& scenario() const { return *scenario_; }
  /// The map every link and path is checked against; null over open ground
  /// (no obstacles, or obstacles that occupy no voxel).
  const Environment* environment() const { return environment_.get(); }

  /// The same map under edited parameters (the replan trials' eve estimate,
  /// a sweep's jammer power): `edited` is validated and shares this world's
  /// map, which is not rebuilt. @throws std::invalid_argument if `edited`
  /// breaks a rule; std::logic_error (the caller's bug) if its `environment`
  /// differs (a different map: make a new world with MakeWorld, or LoadWorld
  /// for a map file).
  World WithScenario(Scenario edited) const;

 private:
  friend World MakeWorld(Scenario scenario, const octomap::OcTree* map_file_tree);
  World(std::shared_ptr<const Scenario> scenario, std::shared_ptr<const Environment> environment)
      : scenario_(std::move(scenario)), environment_(std::move(environment)) {}

  std::shared_ptr<const Scenario> scenario_;        // never null
  std::shared_ptr<const Environment> environment_;  // null: open ground
};

/// Validates `scenario` and builds its map from environment.boxes and
/// .cylinders, with the occupied voxels of `map_file_tree` (the octree read
/// from environment.map_file) added. Reading the map file is sim's job:
/// LoadWorld (sim/io/map_io.hpp) reads it and calls this.
/// @throws std::invalid_argument if the scenario breaks a rule;
///   std::logic_error (the caller's bug: the file was never read) if
///   environment.map_file is set but `map_file_tree` is null.
World MakeWorld(Scenario scenario, const octomap::OcTree* map_file_tree = nullptr);

}  // namespace uavsec
