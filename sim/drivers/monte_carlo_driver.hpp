#pragma once
/// @file
/// A whole Monte Carlo run as `uavsec montecarlo` makes it, callable from
/// the CLI and from bindings: resume from a checkpoint, run the trials this
/// process owns (checkpointing as it goes), merge them from every rank,
/// summarize, and write trials.csv, montecarlo.json and run-info.json
/// (docs/outputs.md). The CLI only parses its flags and prints. Nothing
/// is held per trial: trials stream from the workers (and the other ranks)
/// through the checkpoint, trials.csv and the statistics, so memory does
/// not grow with the trial count (issue 15).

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

/// The processes a run is split over: trial i runs on rank i mod size.
/// Rank 0 merges every rank's trials in index order as they come (it alone
/// writes): a rank r > 0 `send`s its trials in blocks, in index order, and
/// rank 0 `receive`s them, looking without waiting while it runs its own
/// trials and waiting once they are done. Under MPI these are MpiWorld's
/// SendTrials / ReceiveTrials. The default is one process (neither is
/// called). Rank 0 holds only the trials that are ahead of the slowest
/// rank's, so memory does not grow with the trial count either.
struct MonteCarloRanks {
  int rank{0};
  int size{1};
  /// Ranks > 0: (block of this rank's next trials, number of planners).
  std::function<void(const std::vector<Trial>&, int)> send;
  /// Rank 0: (rank, number of planners, wait) -> that rank's next block;
  /// empty if `wait` is false and none has arrived.
  std::function<std::vector<Trial>(int, int, bool)> receive;
  /// Rank 0 holds at most this many trials of any rank ahead of the merge
  /// before it waits for the rank the merge needs (a test makes it small).
  std::size_t max_ahead{16384};
};

struct MonteCarloJob {
  const World* world{nullptr};  ///< the scenario and its map
  std::string scenario_source;       ///< a file, or the built-in scenario's name
  MonteCarloDescription description;  ///< what a checkpoint must match
  std::vector<MonteCarloPlanner> planners;
  MonteCarloOptions options;
  std::string checkpoint;  ///< empty: none; under several ranks each keeps "<path>.rank<r>of<R>"
  std::string out_dir;     ///< written by rank 0
  bool write_trials_csv{true};  ///< false: no trials.csv (`--trials none`)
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
