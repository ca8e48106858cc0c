#include "planners/ao/angle_block.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "models/rotation.hpp"
#include "models/see_bound.hpp"
#include "models/validation.hpp"
#include "planners/ao/beam_transport.hpp"

namespace uavsec {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;

// The objective kept as per-slot terms so a change of phi[n] is rescored in
// O(1) slots: slot n (rates, rotation n-1 -> n) and slot n+1 (rotation n -> n+1).
class AngleObjective {
 public:
  AngleObjective(const SlotScorer& scorer, PlanObjective& objective, const Plan& plan, bool transport)
      : scorer_(scorer), objective_(objective), plan_(plan), transport_(transport) {
    if (transport_) coordinates_ = BeamCoordinatesOf(scorer_, plan_);
    score_ = objective_.Score(plan_);
    dt_ = scorer.scenario().dt_s();
  }

  double see() const { return score_.see_bit_per_hz_per_j; }
  const Plan& plan() const { return plan_; }
  /// The current rows' beams in their own bases (empty without transport).
  const std::vector<BeamCoordinates>& coordinates() const { return coordinates_; }
  int evaluations() const { return evaluations_; }

  /// SEE with phi[n] (axis 0 = x, 2 = z) set to `value`, everything else as now.
  double SeeWith(int n, int axis, double value) {
    const PlanRow old_row = plan_.rows[n];
    plan_.rows[n].phi_rad[axis] = value;
    if (transport_) plan_.rows[n].w = coordinates_[n].At(scorer_, old_row.q_m, plan_.rows[n].phi_rad);
    double secrecy = score_.secrecy_bit_per_hz, energy = score_.total_energy_j;
    for (int m = n; m <= std::min(n + 1, plan_.num_slots()); ++m) {
      const SlotBoundTerms& before = score_.slots[m - 1];
      SlotBoundTerms after = before;
      if (m == n) {
        after = objective_.ScoreSlot(plan_.rows[m - 1], plan_.rows[m]);
        ++evaluations_;
      } else {
        // Slot n + 1 sees row n only through the rotation n -> n + 1: its
        // rates (either objective's) and its other energies are those of
        // its own row, unchanged, so only the MA energy is recomputed, by
        // the function ScoreSlotByBound uses (the same sums to the bit, a
        // third of the rescoring and, with objective=worst, half of the
        // searches saved).
        after.ma_energy_j = RotateArray(scorer_.scenario().ma_rotation, plan_.rows[n].phi_rad,
                                        plan_.rows[m].phi_rad).energy_j;
      }
      secrecy += (after.secrecy_rate_bps_per_hz - before.secrecy_rate_bps_per_hz) * dt_;
      energy += after.energy_j() - before.energy_j();
    }
    plan_.rows[n] = old_row;
    return secrecy / energy;
  }

  /// Replaces every angle (and beam, carried along) and rescores from
  /// scratch (no drift of the sums).
  void SetAngles(const Plan& with_angles) {
    for (int n = 1; n <= plan_.num_slots(); ++n) {
      plan_.rows[n].phi_rad = with_angles.rows[n].phi_rad;
      plan_.rows[n].w = with_angles.rows[n].w;
    }
    if (transport_) coordinates_ = BeamCoordinatesOf(scorer_, plan_);
    score_ = objective_.Score(plan_);
    evaluations_ += plan_.num_slots();
  }

 private:
  const SlotScorer& scorer_;
  PlanObjective& objective_;
  Plan plan_;
  bool transport_;
  // Row n's beam in its basis: every difference and trial of a round moves
  // from the same rows, so their bases are built once per accepted step.
  std::vector<BeamCoordinates> coordinates_;
  BoundScore score_;
  double dt_{1.0};
  int evaluations_{0};
};

// Projection of (a, b) onto |b - a| <= c: move both to the nearest edge of
// the strip, symmetrically.
void ProjectPair(double& a, double& b, double c) {
  const double d = b - a;
  if (std::abs(d) <= c) return;
  const double mid = 0.5 * (a + b), half = 0.5 * std::copysign(c, d);
  a = mid - half;
  b = mid + half;
}

}  // namespace

void AngleBlockOptions::Check(const FieldChecker& c) const {
  c.AtLeast("max_iterations", max_iterations, 0);
  c.NonNegative("tolerance", tolerance);
  c.Positive("initial_step_rad", initial_step_rad);
  c.Require(backtrack_factor > 0.0 && backtrack_factor < 1.0, "backtrack_factor", FieldChecker::Format(backtrack_factor),
            "must be in (0, 1)");
  c.AtLeast("max_backtracks", max_backtracks, 1);
  c.InRange("armijo_kappa", armijo_kappa, 0.0, 1.0);
  c.Positive("difference_step_rad", difference_step_rad);
}

void AngleBlockOptions::Validate() const { ValidateByCheck("AngleBlockOptions", *this); }

std::vector<double> ProjectAngleSequence(const std::vector<double>& a, double start, double limit_rad,
                                         double max_step_rad) {
  if (!(std::abs(start) <= limit_rad) || !(max_step_rad >= 0.0)) {
    throw std::logic_error("ProjectAngleSequence: start outside the box or negative step limit");
  }
  const int n = static_cast<int>(a.size());
  // Dykstra: x_{k+1} = P_i(x_k + p_i), p_i = x_k + p_i - x_{k+1}, cycling
  // through the three sets; converges to the projection of `a` onto their
  // intersection (plain alternating projections would only find some point in it).
  std::vector<double> x = a, p_box(n, 0.0), p_odd(n, 0.0), p_even(n, 0.0), y(n);
  auto clip = [&](double v) { return std::clamp(v, -limit_rad, limit_rad); };
  // Steps k = 1..N join a[k-1] and a[k]; with odd k the pairs are (0,1),
  // (2,3), ... where a[0] = start is fixed (so a[1] is just clipped to the
  // interval around it); with even k, (1,2), (3,4), ...
  auto project_steps = [&](std::vector<double>& v, bool odd) {
    for (int k = odd ? 1 : 2; k <= n; k += 2) {
      if (k == 1) {
        v[0] = std::clamp(v[0], start - max_step_rad, start + max_step_rad);
      } else {
        ProjectPair(v[k - 2], v[k - 1], max_step_rad);
      }
    }
  };
  auto step = [&](std::vector<double>& p, auto&& project) {
    for (int i = 0; i < n; ++i) y[i] = x[i] + p[i];
    std::vector<double> z = y;
    project(z);
    for (int i = 0; i < n; ++i) {
      p[i] = y[i] - z[i];
      x[i] = z[i];
    }
  };
  for (int it = 0; it < 10000; ++it) {
    const std::vector<double> before = x;
    step(p_box, [&](std::vector<double>& v) { for (double& e : v) e = clip(e); });
    step(p_odd, [&](std::vector<double>& v) { project_steps(v, true); });
    step(p_even, [&](std::vector<double>& v) { project_steps(v, false); });
    double change = 0.0;
    for (int i = 0; i < n; ++i) change = std::max(change, std::abs(x[i] - before[i]));
    if (change < 1e-14) break;
  }
  // Dykstra's iterate is feasible only in the limit: finish with a forward
  // pass that makes it exactly feasible (moves of the order of the residual).
  double prev = start;
  for (double& e : x) {
    e = clip(std::clamp(e, prev - max_step_rad, prev + max_step_rad));
    prev = e;
  }
  return x;
}

void ProjectPlanAngles(const Scenario& s, Plan& plan) {
  const int n = plan.num_slots();
  const double dt = s.dt_s();
  for (int axis : {0, 2}) {
    std::vector<double> a(n);
    for (int k = 1; k <= n; ++k) a[k - 1] = plan.rows[k].phi_rad[axis];
    const double omega = axis == 0 ? s.ma_rotation.omega_x_rad_per_s : s.ma_rotation.omega_z_rad_per_s;
    const std::vector<double> p = ProjectAngleSequence(a, s.initial_angles_rad[axis], kHalfPi, omega * dt);
    for (int k = 1; k <= n; ++k) plan.rows[k].phi_rad[axis] = p[k - 1];
  }
  for (int k = 1; k <= n; ++k) plan.rows[k].phi_rad.y() = 0.0;
}

void PointAtEve(const Scenario& s, Plan& plan) {
  for (int k = 1; k <= plan.num_slots(); ++k) {
    const Eigen::Vector3d d = (s.eve.nominal_position_m - plan.rows[k].q_m).normalized();
    plan.rows[k].phi_rad = BoresightAngles(d);
  }
  ProjectPlanAngles(s, plan);
}

Plan OptimizeAngles(const SlotScorer& scorer, const Plan& plan, const AngleBlockOptions& options,
                    AngleBlockReport* report) {
  BoundObjective bound(scorer);
  return OptimizeAngles(scorer, plan, options, bound, report);
}

Plan OptimizeAngles(const SlotScorer& scorer, const Plan& plan, const AngleBlockOptions& options,
                    PlanObjective& objective, AngleBlockReport* report) {
  options.Validate();
  const Scenario& s = scorer.scenario();
  const int n_slots = plan.num_slots();
  AngleObjective f(scorer, objective, plan, options.transport_beams);
  AngleBlockReport r;
  r.status = "iteration cap";
  const double h = options.difference_step_rad;
  int extra_evaluations = 0;
  std::vector<Eigen::Vector2d> last_step, last_grad;  // s_k and g_k of the accepted iterate
  for (; r.iterations < options.max_iterations; ++r.iterations) {
    // Gradient over (phi_x[n], phi_z[n]), n = 1..N, by central differences.
    std::vector<Eigen::Vector2d> grad(n_slots + 1, Eigen::Vector2d::Zero());
    double grad_max = 0.0;
    for (int n = 1; n <= n_slots; ++n) {
      for (int i = 0; i < 2; ++i) {
        const int axis = i == 0 ? 0 : 2;
        const double v = f.plan().rows[n].phi_rad[axis];
        grad[n][i] = (f.SeeWith(n, axis, v + h) - f.SeeWith(n, axis, v - h)) / (2.0 * h);
        grad_max = std::max(grad_max, std::abs(grad[n][i]));
      }
    }
    if (grad_max == 0.0) {
      r.status = "converged";
      break;
    }
    // Trial step: Barzilai-Borwein's s.s / -s.y from the last two iterates
    // (steepest ascent alone creeps along the narrow ridges this objective
    // has), uncapped: Armijo backtracking and the projection bound what it
    // does. Without a usable pair (the first step, or s.y >= 0) the trial
    // moves the steepest coordinate by initial_step_rad (the SEE's gradient
    // is ~1e-3 per rad, so a fixed alpha would be meaningless).
    const double alpha_cap = options.initial_step_rad / grad_max;
    double alpha = alpha_cap;
    if (!last_step.empty()) {
      double ss = 0.0, sy = 0.0;
      for (int n = 1; n <= n_slots; ++n) {
        ss += last_step[n].squaredNorm();
        sy += last_step[n].dot(grad[n] - last_grad[n]);
      }
      if (sy < 0.0) alpha = ss / -sy;
    }
    const double see0 = f.see();
    bool accepted = false;
    for (int b = 0; b < options.max_backtracks; ++b, alpha *= options.backtrack_factor) {
      Plan trial = f.plan();
      for (int n = 1; n <= n_slots; ++n) {
        trial.rows[n].phi_rad.x() += alpha * grad[n][0];
        trial.rows[n].phi_rad.z() += alpha * grad[n][1];
      }
      ProjectPlanAngles(s, trial);
      if (options.transport_beams) TransportBeams(scorer, f.coordinates(), trial);
      // Armijo on the projected step (eq. 22 with the projection's actual
      // move in place of alpha * grad, the standard form for projected ascent).
      double decrease = 0.0;
      for (int n = 1; n <= n_slots; ++n) {
        decrease += grad[n][0] * (trial.rows[n].phi_rad.x() - f.plan().rows[n].phi_rad.x()) +
                    grad[n][1] * (trial.rows[n].phi_rad.z() - f.plan().rows[n].phi_rad.z());
      }
      const BoundScore trial_score = objective.Score(trial);
      extra_evaluations += n_slots;
      if (trial_score.see_bit_per_hz_per_j >= see0 + options.armijo_kappa * decrease &&
          trial_score.see_bit_per_hz_per_j > see0) {
        last_step.assign(n_slots + 1, Eigen::Vector2d::Zero());
        for (int n = 1; n <= n_slots; ++n) {
          last_step[n] = {trial.rows[n].phi_rad.x() - f.plan().rows[n].phi_rad.x(),
                          trial.rows[n].phi_rad.z() - f.plan().rows[n].phi_rad.z()};
        }
        last_grad = grad;
        f.SetAngles(trial);
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      r.status = "no ascent step";
      break;
    }
    if (f.see() - see0 < options.tolerance) {
      ++r.iterations;
      r.status = "converged";
      break;
    }
  }
  r.evaluations = f.evaluations() + extra_evaluations;
  if (report) *report = r;
  return f.plan();
}

}  // namespace uavsec
