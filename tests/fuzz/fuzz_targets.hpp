#pragma once
/// @file
/// One entry point per input format uavsec parses (issue 17): each takes
/// arbitrary bytes, feeds them through the same code the CLI uses, and
/// aborts (std::abort) only when a property that must hold fails; bad input
/// is expected and must end as InputError (or std::invalid_argument for a
/// configuration the code cannot serve). The libFuzzer targets
/// (tests/fuzz/*_fuzz.cpp, preset `fuzz`) call them, and so does the
/// regression test (tests/fuzz/fuzz_regressions_test.cpp), which replays
/// every committed input under tests/fuzz/corpus/ in the normal suite.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace uavsec::fuzz {

/// Scenario YAML through LoadScenarioYaml (validation included), then the
/// world (without the map file) and the writer's round trip: a scenario that
/// loads must print and reload to the same fingerprint.
void ScenarioYaml(const std::uint8_t* data, std::size_t size);

/// A plan CSV against the paper scenario; a plan that parses must print and
/// parse back to the same rows.
void PlanCsv(const std::uint8_t* data, std::size_t size);

/// A Monte Carlo checkpoint (through a temporary file, as the reader reads).
void MonteCarloCheckpoint(const std::uint8_t* data, std::size_t size);

/// A sweep checkpoint (through a temporary file).
void SweepCheckpoint(const std::uint8_t* data, std::size_t size);

/// An OctoMap map file: the first byte picks .bt or .ot, the rest is the file.
void MapFile(const std::uint8_t* data, std::size_t size);

/// Planner options: "NAME\nKEY=VALUE\nKEY=VALUE..." for a built-in planner
/// (MakeBuiltInPlanner's parsing and Validate()).
void PlannerOptions(const std::uint8_t* data, std::size_t size);

/// --vary and --set strings, one per line ("vary KEY=LIST" or "set KEY=VALUE"):
/// the sweep's grid of points on the paper scenario, or the settings.
void VaryAndSet(const std::uint8_t* data, std::size_t size);

/// The targets by name (the corpus folders' names), for the regression test.
struct Target {
  const char* name;
  void (*run)(const std::uint8_t*, std::size_t);
};
const std::vector<Target>& Targets();

}  // namespace uavsec::fuzz
