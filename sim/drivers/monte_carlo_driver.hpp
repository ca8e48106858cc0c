#pragma once
/// @file
/// A whole Monte Carlo run as `uavsec montecarlo` makes it, callable from
/// the CLI and from bindings: resume from a checkpoint, run the trials this
/// process owns (checkpointing as it goes), gather them from every rank,
/// summarize, and write trials.csv, montecarlo.json and run-info.json
/// (docs/outputs.md). The CLI only parses its flags and prints.

#include <chrono>
#include <cstdint>
#include <optional>
#include <functional>
#include <string>
#include <vector>

#include "models/world.hpp"
#include "sim/io/monte_carlo_output.hpp"
#include "sim/monte_carlo.hpp"

namespace uavsec {

/// The processes a run is split over: trial i runs on rank i mod size, and
/// `gather` brings every rank's trials to rank 0 (under MPI, MpiWorld's
/// GatherTrials). The default is one process.
struct MonteCarloRanks {
  int rank{0};
  int size{1};
  /// (this rank's trials, number of planners) -> every trial on rank 0.
  std::function<std::vector<Trial>(const std::vector<Trial>&, int)> gather;
};

struct MonteCarloJob {
  const World* world{nullptr};  ///< the scenario and its map
  std::string scenario_source;       ///< a file, or the built-in scenario's name
  MonteCarloDescription description;  ///< what a checkpoint must match
  std::vector<MonteCarloPlanner> planners;
  MonteCarloOptions options;
  std::string checkpoint;  ///< empty: none; under several ranks each keeps "<path>.rank<r>of<R>"
  std::string out_dir;     ///< written by rank 0
  /// When the command started, for run-info.json's wall_time_s (so that it
  /// counts the scenario's loading and the planners' checks too); default:
  /// when RunMonteCarloJob is called.
  std::optional<std::chrono::steady_clock::time_point> started;
};

struct MonteCarloOutcome {
  std::vector<PlannerStatistics> stats;  ///< rank 0 only
  std::size_t resumed_trials{0};          ///< taken from this rank's checkpoint
  bool wrote_outputs{false};              ///< rank 0
};

/// Runs `job`. `before_trials` runs on rank 0 once the checkpoint is read and
/// before any trial (the CLI proves the output folder writable there), and
/// `progress` is called as trials finish.
/// @throws InputError for a checkpoint of another run or a malformed one.
MonteCarloOutcome RunMonteCarloJob(const MonteCarloJob& job, const MonteCarloRanks& ranks,
                                   const std::function<void()>& before_trials, const MonteCarloProgress& progress);

}  // namespace uavsec
