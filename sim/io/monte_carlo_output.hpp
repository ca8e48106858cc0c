#pragma once
/// @file
/// `uavsec montecarlo` files (docs/outputs.md): trials.csv and
/// montecarlo.json (results only: no timings, hosts or dates, so two runs
/// compare byte for byte), run-info.json (those), and the checkpoint that
/// makes a run resumable.

#include <cstdint>
#include <string>
#include <vector>

#include "sim/monte_carlo.hpp"

namespace uavsec {

/// What identifies a run's trials: a checkpoint written under one
/// description is refused under another. The sample count is not part of
/// it (trial i is the same for any count), so a run can be extended.
struct MonteCarloDescription {
  std::string scenario_fingerprint;  ///< ScenarioFingerprint of the resolved scenario
  std::string mode;           ///< "evaluate" or "replan"
  std::uint64_t seed{1};
  std::string distribution;   ///< "uniform" or "gaussian sigma_m=<v>"
  std::vector<std::string> planners;  ///< "name" or "name{key=value,...}" with options and plugin
};

std::string TrialsCsv(const std::vector<std::string>& planners, const std::vector<Trial>& trials, bool replan);

/// montecarlo.json: the description (scenario by source name), per planner statistics.
std::string MonteCarloJson(const MonteCarloDescription& d, const std::string& scenario_source, std::int64_t samples,
                           const std::vector<PlannerStatistics>& stats, int num_slots);

/// Writes the checkpoint atomically: the description, then every trial in
/// exact (hexadecimal floating-point) form.
void WriteCheckpoint(const std::string& path, const MonteCarloDescription& d, const std::vector<Trial>& trials);

/// The trials of an existing checkpoint (empty if `path` does not exist).
/// @throws InputError if it was written under another description (naming
/// what differs) or is malformed.
std::vector<Trial> ReadCheckpoint(const std::string& path, const MonteCarloDescription& d);

}  // namespace uavsec
