#pragma once
/// @file
/// The alternating-optimization planner of the paper (Algorithm 1) and the
/// three baselines, which are the same loop with some blocks switched off:
///
/// | planner        | trajectory block | angles                      | beam block |
/// |----------------|------------------|-----------------------------|------------|
/// | `proposed`     | yes              | angle block (gradient)      | yes        |
/// | `eve-oriented` | yes              | boresight at the nominal eve | yes       |
/// | `direct`       | no (straight)    | angle block (gradient)      | yes        |
/// | `fixed-antenna`| yes              | initial orientation, fixed  | yes        |
///
/// Each AO iteration runs trajectory -> angles -> beam; a block's result is
/// accepted only if it raises the SEE by the bound, so the recorded SEE
/// never decreases. The loop stops when an iteration gains less than
/// `tolerance` times the SEE or after `max_iterations`. The trajectory and
/// angle blocks carry the beams along (planners/ao/beam_transport.hpp). Offline: the whole mission is
/// planned in Start() and replayed by Command().

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "models/plan.hpp"
#include "models/validation.hpp"
#include "planners/ao/angle_block.hpp"
#include "planners/ao/beam_block.hpp"
#include "planners/ao/objective.hpp"
#include "planners/ao/robust_block.hpp"
#include "planners/ao/trajectory_block.hpp"
#include "planners/planner.hpp"

namespace uavsec {

struct AoPlannerOptions {
  enum class Angles { kOptimize, kEve, kFixed };
  Angles angles{Angles::kOptimize};
  bool optimize_trajectory{true};
  /// Where the angle block starts when no initial plan is given: the
  /// scenario's initial orientation (default), or pointing at the nominal
  /// eve (ignored when an initial plan is given: its angles are the start).
  /// On the paper scenario the two end within 0.05% of each other
  /// (docs/results.md).
  enum class InitAngles { kInitial, kEve };
  InitAngles init_angles{InitAngles::kInitial};
  int max_iterations{15};          ///< AO iterations (Algorithm 1's outer loop)
  /// Stop when an iteration raises the SEE by less than this fraction of it
  /// (relative, so it means the same for any scenario's scale of SEE).
  double tolerance{1e-4};
  TrajectoryBlockOptions trajectory{.transport_beams = true};
  AngleBlockOptions angle{.transport_beams = true};
  /// One Dinkelbach update of lambda per AO iteration: the AO loop itself
  /// repeats the block, and the first update already realizes > 99% of a
  /// block's gain (measured), at a third of the time of running it to convergence.
  BeamBlockOptions beam{.max_dinkelbach_iterations = 1};
  /// What the loop maximizes and accepts by (planners/ao/objective.hpp):
  /// `bound` (the paper's eq. 8, default) or `worst` (the true worst case
  /// over the disk). With `worst` the loop starts from the same planner's
  /// optimum by the bound (from the initial plan when one is given), and
  /// each of worst_iterations iterations runs the robust block
  /// (planners/ao/robust_block.hpp) in place of the bound's three: over the
  /// beams alone, then (direct) over the angles with the beams, then jointly
  /// over the waypoints (when the planner moves them) and the angles (when it
  /// optimizes them) with the beams. The history's SEE stays the bound's;
  /// the IPOPT rounds of the three calls are counted in beam_sdp_solves,
  /// angle_steps and trajectory_solves.
  ObjectiveKind objective{ObjectiveKind::kBound};
  /// The robust blocks' options; max_rounds is the beam block's, the joint
  /// (trajectory / angle) block gets joint_rounds: its rounds cost ~10x more.
  RobustBlockOptions robust{.max_rounds = 40};
  int joint_rounds{12};
  /// AO iterations of the objective=worst loop (each block already iterates
  /// its rounds; measured on the paper scenario, a third iteration adds < 0.1 %).
  int worst_iterations{2};
  /// The worst-case search of the objective=worst loop (its oracle).
  WorstCaseOptions worst_case;

  void Check(const FieldChecker& c) const;
  /// @throws std::invalid_argument naming every bad field.
  void Validate() const;

  /// Applies command-line options (`--option key=value`) on top of `base`;
  /// the keys and their defaults are the table of docs/planners.md.
  /// (`init=PLAN.csv` is read by the caller, which owns file I/O, and
  /// handed over with SetInitialPlan.)
  /// @throws std::invalid_argument on an unknown key or a bad value.
  static AoPlannerOptions FromOptions(const PlannerOptions& options, AoPlannerOptions base);
};

class AoPlanner final : public Planner {
 public:
  AoPlanner(std::string name, AoPlannerOptions options);

  /// Factories of the registered planners (robust: proposed with objective=worst).
  static std::unique_ptr<Planner> MakeProposed(const PlannerOptions& options);
  static std::unique_ptr<Planner> MakeEveOriented(const PlannerOptions& options);
  static std::unique_ptr<Planner> MakeDirect(const PlannerOptions& options);
  static std::unique_ptr<Planner> MakeFixedAntenna(const PlannerOptions& options);
  static std::unique_ptr<Planner> MakeRobust(const PlannerOptions& options);

  /// Starts the AO from `plan` instead of the straight line with zero beams
  /// (checked against the scenario in Start(); baselines then overwrite
  /// what they do not optimize: eve-oriented its angles, fixed-antenna too).
  bool TakesInitialPlan() const override { return true; }
  void SetInitialPlan(Plan plan) override { initial_plan_ = std::move(plan); }

  /// The Gaussian randomization's seed (compare's --seed sets it for all).
  void SetSeed(std::uint64_t seed) override { options_.beam.seed = seed; }

  const AoPlannerOptions& options() const { return options_; }
  const std::vector<PlannerIteration>& iterations() const override { return iterations_; }
  const Plan& plan() const { return plan_; }

 private:
  void DoStart(const World& world) override;
  // The objective=worst loop from `plan` (iteration 0 already recorded).
  void RunWorst(const SlotScorer& scorer, Plan plan);
  SlotCommand DoCommand(const Observation& observation) override;

  AoPlannerOptions options_;
  std::optional<Plan> initial_plan_;
  Plan plan_;
  std::vector<PlannerIteration> iterations_;
};

}  // namespace uavsec
