#pragma once
/// @file
/// The simulation engine: for each slot n = 1..N it asks the planner for a
/// command, checks it against the plan rules, flies it through the rotor
/// dynamics (SUNDIALS-integrated, propulsion energy as an integrated state),
/// turns the gimbal no faster than omega_x, omega_z, and records the state
/// reached. The evaluator then scores both the commanded plan (the paper's
/// slot model) and the flown path (integrated energy, real positions).

#include <functional>
#include <string>
#include <vector>

#include "models/validation.hpp"
#include "models/plan.hpp"
#include "models/scenario.hpp"
#include "planners/planner.hpp"
#include "sim/evaluator.hpp"

namespace uavsec {

/// A flown path that ends farther than this from q_F is flagged
/// (RunResult::reached_end = false): the dynamics could not follow.
inline constexpr double kEndToleranceM = 1.0;

struct EngineOptions {
  /// true: the UAV enters the mission at its first slot's commanded
  /// velocity (no start-up transient, as the slot model assumes); false:
  /// it starts from hover.
  bool start_at_first_slot_velocity{true};
  int deviation_samples_per_slot{4};  ///< where the path deviation is measured
  EvaluatorOptions evaluator;
  /// The rules, for Validate() and for a struct that nests this one.
  void Check(const FieldChecker& c) const;
  void Validate() const;
};

/// One flown slot.
struct FlownSlot {
  double propulsion_energy_j{0.0};  ///< integrated over the slot
  double max_deviation_m{0.0};      ///< max |p(t) - p_ref(t)| at the sample times
  double end_speed_mps{0.0};
  double max_thrust_to_weight{0.0}; ///< max kappa at the sample times
  /// The same flight at kappa = 1 (eq. 9 along the flown speeds): the
  /// difference to propulsion_energy_j is what the extra thrust cost.
  double propulsion_energy_level_j{0.0};
};

/// How a run ended; RunResult::error carries the message beside it.
enum class RunStatus {
  kNotRun,             ///< the default of a RunResult no engine filled in
  kOk,                 ///< every slot flown and scored
  kPlannerFailed,      ///< the planner threw in Start or in a slot's Command
  kInfeasibleCommand,  ///< a command broke the scenario's rules (speed, keep-outs, ...)
  kIntegratorFailed,   ///< the rotor dynamics' integrator failed
};
/// "ok", "not run", "planner failed", "infeasible command", "integrator failed".
const char* ToString(RunStatus status);

struct RunResult {
  RunStatus status{RunStatus::kNotRun};
  bool ok() const { return status == RunStatus::kOk; }
  std::string error;      ///< why the run stopped, naming planner and slot
  int failed_slot{0};     ///< 0 if ok
  int completed_slots{0};
  Plan commanded;         ///< rows 0..completed_slots
  Plan flown;             ///< states reached, same rows
  std::vector<FlownSlot> slots;
  Evaluation planned;     ///< commanded plan, slot model (only if ok)
  Evaluation flown_eval;  ///< flown path, integrated energy (only if ok)
  double max_deviation_m{0.0};
  double max_thrust_n{0.0};  ///< max kappa m g over the mission (mass_kg gives it newtons)
  bool reached_end{false};   ///< flown end within kEndToleranceM of q_F
  double wall_time_s{0.0};
  double planning_time_s{0.0};
  /// An iterative planner's iterations (Planner::iterations()), each
  /// iterate's SEE by the worst case filled in by the engine's evaluator
  /// (NaN with the bound only); empty for other planners.
  std::vector<PlannerIteration> iterations;
  std::vector<double> iteration_see_worst_bit_per_hz_per_j;
  long integrator_steps{0};
  long integrator_rhs_evals{0};
};

class Engine {
 public:
  /// @throws std::invalid_argument if the options are invalid.
  explicit Engine(const World& world, EngineOptions options = {});

  /// Called after each slot with (n, N).
  using Progress = std::function<void(int slot, int num_slots)>;

  /// Flies one mission. A planner that throws, returns NaN or commands an
  /// infeasible row stops the run: the result says which and where, and
  /// keeps everything up to the last completed slot.
  RunResult Run(Planner& planner, const Progress& progress = {}) const;

  const World& world() const { return world_; }
  const Scenario& scenario() const { return world_.scenario(); }

 private:
  World world_;
  EngineOptions options_;
  Evaluator evaluator_;
};

}  // namespace uavsec
