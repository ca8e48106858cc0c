#include "models/world.hpp"

#include <stdexcept>
#include <utility>

namespace uavsec {
namespace {

std::shared_ptr<const std::vector<KeepOut>> KeepOutsOf(const Scenario& s, const Environment* env) {
  if (!env) return std::make_shared<const std::vector<KeepOut>>();
  return std::make_shared<const std::vector<KeepOut>>(
      FlightKeepOuts(*env, s.mission.altitude_m, s.environment.safety_radius_m));
}

}  // namespace

World::World(std::shared_ptr<const Scenario> scenario, std::shared_ptr<const Environment> environment)
    : scenario_(std::move(scenario)),
      environment_(std::move(environment)),
      keep_outs_(KeepOutsOf(*scenario_, environment_.get())) {}

World World::WithScenario(Scenario edited) const {
  edited.Validate();
  if (!(edited.environment == scenario_->environment)) {
    throw std::logic_error("World::WithScenario: scenario '" + edited.name +
                                "' changes `environment`, so its map differs: make a new world with MakeWorld");
  }
  const bool same_altitude = edited.mission.altitude_m == scenario_->mission.altitude_m;
  World out(*this);
  out.scenario_ = std::make_shared<const Scenario>(std::move(edited));
  // The keep-outs depend on the altitude, the map only on `environment`.
  if (!same_altitude) out.keep_outs_ = KeepOutsOf(*out.scenario_, environment_.get());
  return out;
}

World MakeWorld(Scenario scenario, const octomap::OcTree* map_file_tree) {
  scenario.Validate();
  const EnvironmentParams& e = scenario.environment;
  if (!e.map_file.empty() && !map_file_tree) {
    throw std::logic_error("Scenario '" + scenario.name + "': environment.map_file '" + e.map_file +
                                "' is not loaded (make the world with LoadWorld from sim/io/map_io.hpp, which "
                                "reads it)");
  }
  if (e.map_file.empty() && map_file_tree) {
    throw std::logic_error("Scenario '" + scenario.name +
                           "': an octree was given but environment.map_file is empty; no scenario key describes "
                           "its voxels");
  }
  std::shared_ptr<const Environment> map;
  if (!e.empty()) {
    map = std::make_shared<const Environment>(e, map_file_tree);
    if (map->empty()) map = nullptr;  // obstacles that occupy no voxel: open ground
  }
  return World(std::make_shared<const Scenario>(std::move(scenario)), std::move(map));
}

}  // namespace uavsec
