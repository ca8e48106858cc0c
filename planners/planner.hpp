#pragma once
/// @file
/// The planner interface (OMPL's base::Planner / ns-3's Do* pattern). The
/// engine calls Start() once and then Command() once per slot; an offline
/// planner plans the whole mission in DoStart and replays it, an online one
/// reacts to each Observation. The engine never knows a planner by name.

#include <chrono>
#include <cstdint>
#include <exception>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "models/plan.hpp"
#include "models/see_bound.hpp"
#include "models/world.hpp"
#include "models/scenario.hpp"

namespace uavsec {

/// What the planner sees at the start of slot n (n = 1..N): the state the
/// UAV actually reached at the end of slot n - 1.
struct Observation {
  int slot{1};
  double t_s{0.0};
  Eigen::Vector3d q_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d v_mps{Eigen::Vector3d::Zero()};
  Eigen::Vector3d phi_rad{Eigen::Vector3d::Zero()};
};

/// What the planner commands for slot n: the position to reach at its end,
/// the panel angles and the jamming beam (the plan-file row n).
struct SlotCommand {
  Eigen::Vector3d q_m{Eigen::Vector3d::Zero()};
  Eigen::Vector3d phi_rad{Eigen::Vector3d::Zero()};
  Eigen::VectorXcd w;
};

/// Planner options as given on the command line (`--option key=value`);
/// each planner parses its own and rejects keys it does not know.
using PlannerOptions = std::map<std::string, std::string>;

/// Error of a planner: names the planner and, from Command(), the slot.
class PlannerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What one block of an AO iteration did. The text (BlockStatus::ToString)
/// is what iterations.csv and the JSON outputs show, unchanged for users.
enum class BlockOutcome {
  kNone,              ///< "" (iteration 0, the initial plan: no block ran)
  kAccepted,          ///< "accepted": the block raised the objective
  kNoGain,            ///< "no gain": it did not; the iterate before it is kept
  kSkipped,           ///< "skipped": the planner's options leave the block out
  kFailed,            ///< "failed: <detail>": its solver failed (detail: the solver's message)
  kInTrajectoryBlock,  ///< "in the trajectory block": optimized jointly there
  kNotRun,            ///< "not run (<detail>)": e.g. "safety net"
  kReplaced,          ///< "replaced by <detail>'s optimum by the bound (higher worst case)"
};

struct BlockStatus {
  BlockOutcome outcome{BlockOutcome::kNone};
  std::string detail;  ///< kFailed, kNotRun, kReplaced: the message; else empty

  static BlockStatus Failed(std::string why) { return {BlockOutcome::kFailed, std::move(why)}; }
  bool failed() const { return outcome == BlockOutcome::kFailed; }
  std::string ToString() const;
  bool operator==(const BlockStatus&) const = default;
};

/// A violated invariant: a std::logic_error other than std::invalid_argument
/// (which reports a configuration that cannot be served). The AO loop, the
/// planner wrapper and the engine report everything else as a failure of
/// the block, planner or run, and let a bug through: it ends the command
/// with exit 1 (docs/architecture.md, "Exit codes").
bool IsBug(const std::exception& e);

/// One iteration of an iterative planner (iteration 0 is its initial plan):
/// what the compare tool's per-iteration figures plot. SEE and energies are
/// by the bound (the planners' objective); the caller may score `plan` by
/// the worst case.
struct PlannerIteration : EnergyTotals {
  int iteration{0};
  double see_bound_bit_per_hz_per_j{0.0};
  double secrecy_bound_bit_per_hz{0.0};
  double trajectory_time_s{0.0};  ///< wall time of each block in this iteration
  double angle_time_s{0.0};
  double beam_time_s{0.0};
  /// Solver work: IPOPT solves of the trajectory block, gradient steps of
  /// the angle block, CSDP solves of the beam block and how many slot
  /// solutions were exactly rank one or recovered by Gaussian randomization.
  int trajectory_solves{0};
  int angle_steps{0};
  int beam_sdp_solves{0};
  int beam_rank_one{0};
  int beam_randomized{0};
  /// Per block (BlockOutcome); a failed block keeps the iterate before it,
  /// unless its last accepted step raised the SEE: the detail then ends in
  /// " (its last accepted step kept)".
  BlockStatus trajectory_status;
  BlockStatus angle_status;
  BlockStatus beam_status;
  Plan plan;  ///< the accepted iterate after this iteration
};

/// Fills iteration k's number, iterate and score by the bound into `it`
/// (block times, counts and statuses are the caller's): how a planner,
/// built in or a plugin, records its history.
void RecordIteration(int k, const BoundScore& score, const Plan& plan, PlannerIteration& it);

class Planner {
 public:
  virtual ~Planner() = default;
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  const std::string& name() const { return name_; }

  /// Prepares for a mission in `world` (its scenario and map). Wraps any
  /// exception of DoStart in a PlannerError naming the planner; times the call.
  void Start(const World& world);

  /// The command for observation.slot. Wraps exceptions as Start does and
  /// adds the slot; rejects a beam of the wrong size or non-finite values.
  /// Feasibility against the scenario is the engine's check.
  SlotCommand Command(const Observation& observation);

  /// The iterations of an iterative planner's last Start(); empty for others.
  virtual const std::vector<PlannerIteration>& iterations() const;

  /// The command's --seed (compare, montecarlo), for a planner that draws
  /// random numbers; called before Start. The default ignores it.
  virtual void SetSeed(std::uint64_t seed);

  /// Whether the planner can start from a given plan (option init=PLAN.csv).
  virtual bool TakesInitialPlan() const { return false; }
  /// The plan to start from, already checked against the scenario; called
  /// before Start, and only if TakesInitialPlan().
  virtual void SetInitialPlan(Plan plan);

  /// Wall time spent in Start and Command so far.
  double planning_time_s() const { return planning_time_s_; }

 protected:
  explicit Planner(std::string name) : name_(std::move(name)) {}

 private:
  virtual void DoStart(const World& world) = 0;
  virtual SlotCommand DoCommand(const Observation& observation) = 0;

  std::string name_;
  int num_elements_{0};
  double planning_time_s_{0.0};
};

}  // namespace uavsec
