#include "models/world.hpp"

#include <stdexcept>
#include <utility>

namespace uavsec {

World World::WithScenario(Scenario edited) const {
  edited.Validate();
  if (!(edited.environment == scenario_->environment)) {
    throw std::logic_error("World::WithScenario: scenario '" + edited.name +
                                "' changes `environment`, so its map differs: make a new world with MakeWorld");
  }
  return World(std::make_shared<const Scenario>(std::move(edited)), environment_);
}

World MakeWorld(Scenario scenario, const octomap::OcTree* map_file_tree) {
  scenario.Validate();
  const EnvironmentParams& e = scenario.environment;
  if (!e.map_file.empty() && !map_file_tree) {
    throw std::logic_error("Scenario '" + scenario.name + "': environment.map_file '" + e.map_file +
                                "' is not loaded (make the world with LoadWorld from sim/io/map_io.hpp, which "
                                "reads it)");
  }
  std::shared_ptr<const Environment> map;
  if (!e.empty()) {
    map = std::make_shared<const Environment>(e, map_file_tree);
    if (map->empty()) map = nullptr;  // obstacles that occupy no voxel: open ground
  }
  return World(std::make_shared<const Scenario>(std::move(scenario)), std::move(map));
}

}  // namespace uavsec
