#include "sim/engine.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "models/propulsion.hpp"
#include "models/rotor_dynamics.hpp"
#include "sim/ode_integrator.hpp"

namespace uavsec {

const char* ToString(RunStatus status) {
  switch (status) {
    case RunStatus::kNotRun: return "not run";
    case RunStatus::kOk: return "ok";
    case RunStatus::kPlannerFailed: return "planner failed";
    case RunStatus::kInfeasibleCommand: return "infeasible command";
    case RunStatus::kIntegratorFailed: return "integrator failed";
  }
  return "?";
}

void EngineOptions::Check(const FieldChecker& c) const {
  c.AtLeast("deviation_samples_per_slot", deviation_samples_per_slot, 1);
  evaluator.Check(c.Nested("evaluator"));
}

void EngineOptions::Validate() const { ValidateByCheck("EngineOptions", *this); }

Engine::Engine(const World& world, EngineOptions options)
    : world_(world), options_((options.Validate(), options)), evaluator_(world_, options_.evaluator) {}

RunResult Engine::Run(Planner& planner, const Progress& progress) const {
  const auto wall_start = std::chrono::steady_clock::now();
  const Scenario& s = world_.scenario();
  const RotorDynamicsParams& dyn = s.dynamics;
  const int n_slots = s.mission.num_slots;
  const double dt = s.dt_s();
  RunResult result;

  PlanRow start;
  start.t_s = 0.0;
  start.q_m = s.mission.start_m;
  start.phi_rad = s.initial_angles_rad;
  start.w = Eigen::VectorXcd::Zero(s.num_ma_elements());
  result.commanded.rows.push_back(start);
  result.flown.rows.push_back(start);

  // State y = (p_W [m], v_W [m/s], E [J], E_level [J]); the energy is
  // integrated, not summed afterwards, so it sees every acceleration inside
  // a slot; E_level is the same flight at kappa = 1, to split off the
  // thrust's share.
  SegmentReference ref;
  OdeIntegrator ode(8, [&](double t, const double* y, double* dy) {
    const Eigen::Map<const Eigen::Vector3d> p(y), v(y + 3);
    const Eigen::Vector3d a = TrackingAcceleration(dyn, s.mission.max_speed_mps, ref, t, p, v);
    for (int i = 0; i < 3; ++i) {
      dy[i] = v[i];
      dy[3 + i] = a[i];
    }
    dy[6] = PropulsionPowerWithThrust_w(s.propulsion, v.norm(), ThrustToWeight(dyn, a));
    dy[7] = PropulsionPower_w(s.propulsion, v.norm());  // the same flight at kappa = 1
  }, dyn.rtol, dyn.atol);

  auto fail = [&](RunStatus status, int slot, const std::string& why) {
    result.status = status;
    result.failed_slot = slot;
    result.error = why;
  };

  try {
    planner.Start(world_);
  } catch (const std::exception& e) {
    if (IsBug(e)) throw;  // a bug ends the command (exit 1), not just this run
    fail(RunStatus::kPlannerFailed, 0, e.what());
  }
  Eigen::VectorXd y = Eigen::VectorXd::Zero(8);
  y.head<3>() = s.mission.start_m;
  // The flown path at every deviation sample, for the collision check.
  std::vector<Eigen::Vector3d> flown_path{s.mission.start_m};
  Eigen::Vector3d phi = s.initial_angles_rad;
  bool ode_started = false;
  for (int n = 1; n <= n_slots && result.error.empty(); ++n) {
    const double t0 = (n - 1) * dt;
    Observation obs{n, t0, y.head<3>(), y.segment<3>(3), phi};
    SlotCommand cmd;
    try {
      cmd = planner.Command(obs);
    } catch (const std::exception& e) {
      if (IsBug(e)) throw;
      fail(RunStatus::kPlannerFailed, n, e.what());
      break;
    }
    PlanRow row;
    row.t_s = n * dt;
    row.q_m = cmd.q_m;
    row.phi_rad = cmd.phi_rad;
    row.w = cmd.w;
    std::vector<PlanViolation> violations;
    AppendRowViolations(world_, &result.commanded.rows.back(), row, n, options_.evaluator.tolerances, violations);
    if (!violations.empty()) {
      std::string detail = FormatViolations(violations);
      if (!detail.empty() && detail.back() == '\n') detail.pop_back();
      fail(RunStatus::kInfeasibleCommand, n, "planner '" + planner.name() + "', slot " + std::to_string(n) + ": infeasible command: " + detail);
      break;
    }
    const PlanRow& prev_cmd = result.commanded.rows.back();
    ref = {prev_cmd.q_m, (row.q_m - prev_cmd.q_m) / dt, t0};
    if (!ode_started && options_.start_at_first_slot_velocity) y.segment<3>(3) = ref.velocity_mps;
    // The reference jumps at every slot boundary: restart the stepper there
    // so no step (nor its first-same-as-last stage) spans the jump.
    ode.Reset(t0, y);
    ode_started = true;
    FlownSlot flown;
    const double e0 = y[6], e0_level = y[7];
    try {
      for (int k = 1; k <= options_.deviation_samples_per_slot; ++k) {
        const double t = t0 + dt * k / options_.deviation_samples_per_slot;
        y = ode.AdvanceTo(k == options_.deviation_samples_per_slot ? n * dt : t);
        flown_path.push_back(y.head<3>());
        const Eigen::Vector3d p_ref = ref.from_m + (t - t0) * ref.velocity_mps;
        flown.max_deviation_m = std::max(flown.max_deviation_m, (y.head<3>() - p_ref).norm());
        const Eigen::Vector3d a =
            TrackingAcceleration(dyn, s.mission.max_speed_mps, ref, t, y.head<3>(), y.segment<3>(3));
        flown.max_thrust_to_weight = std::max(flown.max_thrust_to_weight, ThrustToWeight(dyn, a));
      }
    } catch (const std::exception& e) {
      if (IsBug(e)) throw;
      fail(RunStatus::kIntegratorFailed, n, std::string("integrator failed in slot ") + std::to_string(n) + ": " + e.what());
      break;
    }
    flown.propulsion_energy_j = y[6] - e0;
    flown.propulsion_energy_level_j = y[7] - e0_level;
    flown.end_speed_mps = y.segment<3>(3).norm();
    // The gimbal turns at most omega dt per slot; a feasible command never
    // asks for more, so the panel reaches it (clamped all the same).
    for (int axis : {0, 2}) {
      const double limit = (axis == 0 ? s.ma_rotation.omega_x_rad_per_s : s.ma_rotation.omega_z_rad_per_s) * dt;
      phi[axis] += std::clamp(row.phi_rad[axis] - phi[axis], -limit, limit);
    }
    PlanRow reached = row;
    reached.q_m = y.head<3>();
    reached.phi_rad = phi;
    result.commanded.rows.push_back(row);
    result.flown.rows.push_back(reached);
    result.slots.push_back(flown);
    result.max_deviation_m = std::max(result.max_deviation_m, flown.max_deviation_m);
    result.max_thrust_n = std::max(result.max_thrust_n, flown.max_thrust_to_weight * dyn.mass_kg * dyn.gravity_mps2);
    result.completed_slots = n;
    if (progress) progress(n, n_slots);
  }
  result.reached_end = result.completed_slots == n_slots &&
                       (result.flown.rows.back().q_m - s.mission.end_m).norm() <= kEndToleranceM;
  if (result.error.empty()) {
    result.status = RunStatus::kOk;
    result.planned = evaluator_.Evaluate(result.commanded);
    std::vector<double> energies;
    for (const FlownSlot& f : result.slots) energies.push_back(f.propulsion_energy_j);
    result.flown_eval = evaluator_.EvaluateFlown(result.flown, energies);
    // Between its samples (not only at slot ends) the flown path must keep
    // the safety radius: the commanded one does by the row checks above,
    // but the UAV lags and overshoots its reference.
    if (const std::optional<PathCollision> c = FirstPathCollision(world_, flown_path)) {
      const int slot = c->segment / options_.deviation_samples_per_slot + 1;
      result.flown_eval.valid = false;
      result.flown_eval.violations.push_back(
          {"collision", slot,
           "the flown path comes within safety_radius_m = " + FieldChecker::Format(s.environment.safety_radius_m) +
               " m of an obstacle at (" + FieldChecker::Format(c->point_m.x()) + ", " +
               FieldChecker::Format(c->point_m.y()) + ", " + FieldChecker::Format(c->point_m.z()) + ") m in slot " +
               std::to_string(slot)});
    }
  }
  result.iterations = planner.iterations();
  for (const PlannerIteration& it : result.iterations) {
    // The planner's iterates are valid by construction; an invalid one is
    // reported as NaN rather than scored.
    const Evaluation ev = evaluator_.Evaluate(it.plan);
    result.iteration_see_worst_bit_per_hz_per_j.push_back(
        ev.valid && options_.evaluator.worst_case ? ev.totals.see_worst_bit_per_hz_per_j
                                                  : std::numeric_limits<double>::quiet_NaN());
  }
  if (ode_started) {
    const OdeIntegrator::Stats st = ode.stats();
    result.integrator_steps = st.steps;
    result.integrator_rhs_evals = st.rhs_evals;
  }
  result.planning_time_s = planner.planning_time_s();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

}  // namespace uavsec
