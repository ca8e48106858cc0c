// uavsec map: build the scenario's city and write it as an OctoMap file.

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "models/environment.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/map_io.hpp"
#include "tools/cli_common.hpp"

namespace uavsec::cli {
namespace {

struct MapArgs {
  std::string scenario_path, out_path;
  std::vector<std::string> sets;
};

int RunMap(const MapArgs& a) {
  if (std::filesystem::path(a.out_path).extension() != ".bt") {
    throw InputError("map: --out " + a.out_path + ": the file must end in .bt (OctoMap binary tree)");
  }
  const LoadedScenario loaded = LoadScenarioOrBuiltIn(a.scenario_path, a.sets);
  const EnvironmentParams& params = loaded.scenario().environment;
  // Open ground has no map in its world: the file is then an empty tree.
  EnvironmentParams none;
  none.resolution_m = params.resolution_m;
  const Environment open_ground(none);
  const Environment& env = loaded.world.environment() ? *loaded.world.environment() : open_ground;
  WriteMapFile(a.out_path, env);
  std::cout << "wrote " << a.out_path << ": " << env.occupied_voxels() << " occupied voxels of "
            << params.resolution_m << " m (" << loaded.source << ")\n";
  return kExitOk;
}

}  // namespace

Command AddMapCommand(CLI::App& app) {
  auto a = std::make_shared<MapArgs>();
  CLI::App* map = app.add_subcommand("map", "Build the scenario's environment and write it as an OctoMap file");
  map->add_option("scenario", a->scenario_path, "SCENARIO.yaml (default: built-in paper scenario, which has no buildings)");
  AddSetOption(map, a->sets);
  map->add_option("--out", a->out_path, "OctoMap binary tree to write (.bt)")->required()->option_text("FILE.bt");
  map->footer(
      "Example:\n  uavsec map scenarios/urban.yaml --out city.bt && octovis city.bt\n"
      "Buildings come from environment.boxes / environment.cylinders and environment.map_file (docs/scenario.md).\n");
  return {map, [a] { return RunMap(*a); }};
}

}  // namespace uavsec::cli
