#pragma once
/// @file
/// `uavsec sweep`: the planners head to head at every point of a parameter
/// range (docs/outputs.md, "sweep"). A point is the base scenario with one
/// value of each --vary axis set (sim/io/scenario_settings.hpp); at each
/// point the planners run what `uavsec compare` runs (RunComparison, the
/// same code), and with `mc_samples` what `uavsec montecarlo` evaluates
/// (each plan scored at that many true eve positions, the same draws).
///
/// Determinism: a point's result depends only on its scenario, the
/// planners and the seed, and is kept as exact text (numbers in round-trip
/// form); the outputs are made from those texts in point order, so
/// sweep.csv and sweep.json are byte-identical whatever the worker count,
/// the rank count, or how often the sweep was killed and resumed.
/// Timings go to run-info.json only.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/world.hpp"
#include "planners/planner.hpp"
#include "sim/engine.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/sweep_grid.hpp"

namespace uavsec {

/// One planner of the sweep: its name and options (for the record) and how
/// to make it for a point's world.
struct SweepPlanner {
  std::string name;
  PlannerOptions options;
  std::string plugin;
  std::function<std::unique_ptr<Planner>(const World&)> make;
};

struct SweepOptions {
  EngineOptions engine;          ///< as compare's (--bound-only, --certify)
  std::int64_t mc_samples{0};    ///< 0: no Monte Carlo columns
  std::uint64_t seed{1};         ///< the Monte Carlo draws' (the planners' is in their makers)
  int threads{0};                ///< worker processes; 0: every core
  std::string checkpoint;        ///< "": none; several ranks keep "<path>.rank<r>of<R>"
  std::string keep_runs_dir;     ///< "": none; else each point's compare folder under it, point<index>/
  void Validate() const;         ///< @throws std::invalid_argument
};

/// The processes a sweep is split over: point i runs on rank i mod size,
/// and ranks > 0 `send` their points' results (as text) to rank 0, which
/// `receive`s them. Default: one process.
struct SweepRanks {
  int rank{0};
  int size{1};
  std::function<void(const std::string&)> send;
  std::function<std::string(int from)> receive;
  /// Every rank: true if `ok` is true on every rank (checked before rank 0
  /// claims the output folder, so that one rank's bad checkpoint stops all).
  std::function<bool(bool ok)> all_true;
};

/// Bad input that every rank knows of (a checkpoint refused on one rank,
/// agreed by all before anything ran): each rank ends by itself, without
/// aborting the others (which could cut the refusing rank's message off).
class SweepInputErrorOnEveryRank : public InputError {
 public:
  using InputError::InputError;
};

/// What the outputs are made of: per point, in point order, its result text.
struct SweepResults {
  std::vector<std::string> points;  ///< rank 0: every point's; other ranks: empty
  std::int64_t resumed_points{0};   ///< taken from this rank's checkpoint
  int workers{0};                   ///< worker processes (or 1: in-process) this rank ran points in
  std::int64_t failed_runs{0};      ///< (point, planner) runs that failed (rank 0)
  /// --keep-runs: the files the points' compare folders got (paths as
  /// written, by whichever process ran the point), for the output folder's record.
  std::vector<std::string> kept_files;
};

/// What sweep.json records of the options: worst_case, certify,
/// mc_samples, seed (SweepJson's `run`).
nlohmann::json SweepRunJson(const SweepOptions& options);

/// What a checkpoint must match: the sweep's inputs, in one line.
std::string SweepDescription(const Scenario& base, const std::vector<SweepAxis>& axes,
                             const std::vector<SweepPlanner>& planners, const SweepOptions& options);

/// Every point's world (its map read) with every planner built for it, so
/// that a planner option a point's scenario refuses is bad input before any
/// run. @throws InputError listing every (point, planner) that failed.
std::vector<World> BuildSweepWorlds(const std::vector<SweepPoint>& points, const std::vector<SweepPlanner>& planners);

/// Runs every point of this rank (resuming from the checkpoint), in
/// parallel worker processes; `progress(done, total)` as points finish.
/// `worlds` are BuildSweepWorlds'. `source` names the base scenario in the
/// kept compare folders. `before_points` runs on rank 0 once the checkpoint
/// is read and before any point (the CLI claims the output folder there).
/// @throws InputError for a checkpoint of another sweep or a malformed one.
SweepResults RunSweep(const std::vector<SweepPoint>& points, const std::vector<World>& worlds,
                      const std::vector<SweepPlanner>& planners, const SweepOptions& options,
                      const std::string& description, const std::string& source, const SweepRanks& ranks,
                      const std::function<void()>& before_points,
                      const std::function<void(std::int64_t, std::int64_t)>& progress);

}  // namespace uavsec
