#pragma once
/// @file
/// Monte Carlo over where the eve really is (docs/outputs.md, "montecarlo").
///
/// evaluate mode: each planner plans once against the nominal eve; trial i
/// places the true, static eve at EveSampler::TruePosition(i) and scores
/// every plan there (true distances and array responses, as the worst-case
/// search does at one point). replan mode: trial i also draws an estimate
/// within eps of the truth, every planner plans against the estimate (a
/// scenario with the nominal eve moved there) and is scored at the truth.
///
/// Determinism: a trial's result depends only on the seed and its index;
/// trials reach their sink in index order, the sums run in index order and
/// the percentiles come from a total sort, so the output is bit-identical
/// for any thread count, rank count or completion order. Nothing is kept
/// per trial: memory does not grow with the trial count (issue 15).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "models/validation.hpp"
#include "models/scenario.hpp"
#include "models/world.hpp"
#include "planners/planner.hpp"
#include "sim/eve_sampler.hpp"

namespace uavsec {

/// Builds a fresh planner (replan mode builds one per trial and thread).
using PlannerMaker = std::function<std::unique_ptr<Planner>()>;

struct MonteCarloPlanner {
  std::string name;
  PlannerMaker make;
};

struct MonteCarloOptions {
  enum class Mode { kEvaluate, kReplan };
  Mode mode{Mode::kEvaluate};
  std::int64_t samples{1000};
  std::uint64_t seed{1};
  EveDistribution distribution;
  /// 0: every core (std::thread::hardware_concurrency). In replan mode
  /// with more than one, the trials run in that many forked worker
  /// processes (sim/worker_processes.hpp: the solvers are not thread-safe).
  int threads{0};
  /// The rules, for Validate() and for a struct that nests this one.
  void Check(const FieldChecker& c) const;
  void Validate() const;
};

/// One planner in one trial.
struct TrialScore {
  bool ok{false};               ///< false: the planner failed on this trial (replan mode)
  double see_bit_per_hz_per_j{0.0};
  double secrecy_bit_per_hz{0.0};
  int outage_slots{0};          ///< slots with zero secrecy rate
};

struct Trial {
  std::int64_t index{0};
  Eigen::Vector2d eve_m{Eigen::Vector2d::Zero()};
  Eigen::Vector2d estimate_m{Eigen::Vector2d::Constant(std::nan(""))};  ///< replan mode only
  std::vector<TrialScore> scores;  ///< one per planner, in the planners' order
};

/// A trial as doubles (MPI blocks, worker processes): index, eve (2),
/// estimate (2), then per planner ok, SEE, secrecy, outage slots. Doubles
/// carry every field exactly (indices and counts are far below 2^53).
constexpr std::size_t TrialDoubles(std::size_t num_planners) { return 5 + 4 * num_planners; }
void AppendTrialDoubles(const Trial& t, std::vector<double>* out);
/// The trial at v[0 .. TrialDoubles(num_planners)).
Trial TrialFromDoubles(const double* v, std::size_t num_planners);

struct PlannerStatistics {
  std::string name;
  std::int64_t trials{0};         ///< trials the planner completed
  std::int64_t failed_trials{0};
  double mean_see{0.0};
  double ci95_low_see{0.0}, ci95_high_see{0.0};  ///< mean +- 1.96 s / sqrt(n)
  double sd_see{0.0};
  double p5_see{0.0}, p50_see{0.0}, p95_see{0.0};
  double p5_secrecy{0.0}, p50_secrecy{0.0}, p95_secrecy{0.0};
  double outage_slot_probability{0.0};     ///< share of (trial, slot) pairs with zero secrecy rate
  double outage_mission_probability{0.0};  ///< share of trials with zero total secrecy
  std::int64_t worst_trial{-1};
  double worst_see{0.0};
  Eigen::Vector2d worst_eve_m{Eigen::Vector2d::Zero()};
  /// evaluate mode: the plan's SEE by the paper's bound (what the planner
  /// believed); NaN in replan mode (one plan per trial).
  double bound_see{std::nan("")};
  /// The empirical CDF of the SEE, as figures draw it (CdfPositions):
  /// vertices (cdf_see[i], cdf_fraction[i]), at most kCdfPoints + 1.
  std::vector<double> cdf_see, cdf_fraction;
};

/// Scores one fixed plan at eve points, fast (the evaluate mode's hot
/// path): everything that does not depend on the eve is prepared once, and
/// many points go through each slot together, SIMD across the points
/// (models/eve_batch.hpp).
class PointScorer {
 public:
  /// `link_maps`: in a city, prove the BS's and each slot's UAV's link
  /// factors over the eve's disk first (models/link_factor_map.hpp; ~10 ms
  /// for 40 slots, then most points cast no ray; the same scores either
  /// way). Worth it from some 10^4 eve-slot evaluations on; a replan trial,
  /// which scores one point, passes false.
  PointScorer(const World& world, const Plan& plan, bool link_maps = true);
  /// Samples from which a run over a whole trial set builds the link maps
  /// (they cost ~10 ms a plan and save ~0.4 us per ray).
  static constexpr long kLinkMapsFromSamples = 1000;
  /// SEE, secrecy and outage slots with the eve standing at (x, y, 0).
  TrialScore Score(const Eigen::Vector2d& eve_xy_m) const;
  /// Score() of eve_xy_m[i] into out[i] for i < n; a point's score does not
  /// depend on the others in the batch (bit for bit: eve_batch.hpp).
  void ScoreBatch(const Eigen::Vector2d* eve_xy_m, std::size_t n, TrialScore* out) const;
  /// Eve-slot evaluations per Score() call (the throughput unit).
  int slots() const { return static_cast<int>(slots_.size()); }

 private:
  struct Prepared;
  std::shared_ptr<const Prepared> prepared_;
  std::vector<int> slots_;
};

/// Progress callback: (finished trials, total).
using MonteCarloProgress = std::function<void(std::int64_t done, std::int64_t total)>;

/// The trials one process runs: indices first, first + stride, ...
/// (`count` of them). Trial i of a run over R ranks belongs to rank i mod R.
struct TrialRange {
  std::int64_t first{0};
  std::int64_t stride{1};
  std::int64_t count{0};
  std::int64_t index(std::int64_t j) const { return first + stride * j; }
  /// Rank `rank` of `ranks`' share of trials [0, samples), less the first
  /// `done` of it (a checkpoint's).
  static TrialRange Share(std::int64_t samples, int rank = 0, int ranks = 1, std::int64_t done = 0);
};

/// Receives finished trials, in index order, on the thread that called RunTrials.
using TrialSink = std::function<void(Trial&&)>;

/// Runs the trials of `range` and hands each to `sink` in index order.
/// Workers run ahead of the sink by a bounded window of chunks, so memory
/// does not grow with the count. A throwing sink stops the run (its
/// exception leaves RunTrials once the workers have stopped).
/// `bound_see` (if given): per planner, its plan's SEE by the bound
/// (evaluate mode; NaN in replan mode), also when `range` is empty.
/// @throws std::invalid_argument on bad options.
void RunTrials(const World& world, const std::vector<MonteCarloPlanner>& planners, const MonteCarloOptions& options,
               const TrialRange& range, const TrialSink& sink, const MonteCarloProgress& progress,
               std::vector<double>* bound_see);

/// RunTrials of `range` (default: every trial), collected in a vector: for
/// tests, benchmarks and runs small enough to keep.
std::vector<Trial> CollectTrials(const World& world, const std::vector<MonteCarloPlanner>& planners,
                                 const MonteCarloOptions& options, std::vector<double>* bound_see = nullptr,
                                 const TrialRange* range = nullptr);

}  // namespace uavsec
