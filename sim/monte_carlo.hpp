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
/// trials are stored by index and the statistics are summed in index order,
/// so the output is bit-identical for any thread count, rank count or
/// completion order.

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
  int threads{0};  ///< 0: every core (std::thread::hardware_concurrency)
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
};

/// Scores one fixed plan at eve points, fast (the evaluate mode's hot
/// path): everything that does not depend on the eve is prepared once, and
/// many points go through each slot together, SIMD across the points
/// (models/eve_batch.hpp).
class PointScorer {
 public:
  PointScorer(const World& world, const Plan& plan);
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

/// Runs trials [0, samples) that `owns(i)` accepts (every one by default;
/// MPI ranks pass their share) and are not in `done` (a checkpoint's).
/// Returns the new trials, sorted by index. `on_batch` is called from the
/// calling thread with each batch of finished trials (for checkpoints).
/// @throws std::invalid_argument on bad options.
std::vector<Trial> RunTrials(const World& world, const std::vector<MonteCarloPlanner>& planners,
                             const MonteCarloOptions& options, const std::vector<std::int64_t>& skip,
                             const std::function<bool(std::int64_t)>& owns,
                             const std::function<void(const std::vector<Trial>&)>& on_batch,
                             const MonteCarloProgress& progress, std::vector<double>* bound_see);

/// Statistics per planner over `trials` (all trials, sorted by index).
std::vector<PlannerStatistics> Summarize(const std::vector<std::string>& names, const std::vector<Trial>& trials,
                                         int num_slots);

}  // namespace uavsec
