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
#include <vector>

#include "models/environment.hpp"
#include "models/keep_out.hpp"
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
  /// The shapes flight at the mission's altitude keeps out of, with
  /// environment.safety_radius_m (FlightKeepOuts); empty over open ground.
  /// Computed with the world: with a map file they walk every octree leaf,
  /// too slow for each trajectory step of each replan trial.
  const std::vector<KeepOut>& keep_outs() const { return *keep_outs_; }

  // Copies share the scenario and the map. No move: a moved-from world
  // would hold a null scenario, and a copy costs two reference counts.
  World(const World&) = default;
  World& operator=(const World&) = default;

  /// The same map under edited parameters (the replan trials' eve estimate,
  /// a sweep's jammer power): `edited` is validated and shares this world's
  /// map, which is not rebuilt. @throws std::invalid_argument if `edited`
  /// breaks a rule; std::logic_error (the caller's bug) if its `environment`
  /// differs (a different map: make a new world with MakeWorld, or LoadWorld
  /// for a map file).
  World WithScenario(Scenario edited) const;

 private:
  friend World MakeWorld(Scenario scenario, const octomap::OcTree* map_file_tree);
  World(std::shared_ptr<const Scenario> scenario, std::shared_ptr<const Environment> environment);

  std::shared_ptr<const Scenario> scenario_;        // never null
  std::shared_ptr<const Environment> environment_;  // null: open ground
  std::shared_ptr<const std::vector<KeepOut>> keep_outs_;  // never null
};

/// Validates `scenario` and builds its map from environment.boxes and
/// .cylinders, with the occupied voxels of `map_file_tree` (the octree read
/// from environment.map_file) added. Reading the map file is sim's job:
/// LoadWorld (sim/io/map_io.hpp) reads it and calls this.
/// @throws std::invalid_argument if the scenario breaks a rule;
///   std::logic_error (the caller's bug) if environment.map_file is set but
///   `map_file_tree` is null (the file was never read), or a tree is given
///   for a scenario without a map file (its voxels would be in the map but
///   in no keep-out, and no scenario would describe them).
World MakeWorld(Scenario scenario, const octomap::OcTree* map_file_tree = nullptr);

}  // namespace uavsec
