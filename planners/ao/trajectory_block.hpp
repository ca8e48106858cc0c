#pragma once
/// @file
/// The trajectory block of the alternating optimization (paper Section
/// III-A, eqs. 16-18): with panel angles and beams fixed, move the waypoints
/// q[1..N-1] to raise the SEE by the bound.
///
/// The paper's auxiliary variables (mu, tau for the jammer-user and
/// jammer-eve distances, chi for the induced propulsion power) make the
/// objective's parts concave or convex in them; the non-convex constraints
/// and the convex parts of the secrecy rate are linearized around the
/// current trajectory (SCA), the ratio is handled by Dinkelbach's method,
/// and each subproblem (convex with the paper's chi surrogate, see
/// PropulsionSurrogate) is solved by IPOPT (planners/solvers/ipopt_nlp.hpp).
/// The array gains |g^H w|^2 are held at the current trajectory's values (the
/// paper does the same); a trust region keeps the step where that holds.
///
/// Each round: lambda = SEE of the current plan by the bound; one IPOPT solve
/// of the Dinkelbach surrogate (tight at the current plan, derivation in
/// trajectory_block.cpp); the step is then accepted at the first of
/// t = 1, 1/2, 1/4, 1/8 of its length that raises the TRUE bound SEE
/// (ScorePlanByBound, array gains recomputed), else the trust region shrinks.
/// Every round after the first starts IPOPT from the previous round's
/// multipliers when its rows have the previous round's pattern (a warm
/// start), and only from this call's own rounds, so the result never
/// depends on earlier solves.
/// Because the gains' dependence on q is ignored, the block stops at a point
/// where the model's step is no longer an ascent direction of the true SEE,
/// not at a stationary point of it.
///
/// Thread safety: OptimizeTrajectory only reads `scorer` and `plan`; calls on
/// distinct plans may run concurrently.

#include <string>

#include "models/validation.hpp"
#include "models/plan.hpp"
#include "models/slot_scorer.hpp"
#include "planners/ao/objective.hpp"

namespace uavsec {

/// How a subproblem models the propulsion energy E_prop = sum_n P_UAV(v[n]) dt.
enum class PropulsionSurrogate {
  /// P_UAV(|q[n] - q[n-1]| / dt) itself, with exact derivatives. The
  /// subproblem is then non-convex where P_UAV is (hover-like speeds), which
  /// IPOPT handles locally; the energy part is exact, so a round goes as far
  /// as the rate model and the trust region let it. The default: without
  /// jamming it reaches the minimum-energy path from a 25 m bend in 2 accepted rounds.
  kExact,
  /// The paper's eqs. 17 and 18f (Zeng et al. 2019): the induced term
  /// P1 y[n] with an auxiliary y[n] >= 0, 1/y^2 <= y^2 + v^2 / v0^2
  /// linearized at the current trajectory. Convex and conservative (an upper
  /// bound of E_prop, tight at the current trajectory), but it drops the
  /// induced term's negative curvature across the flight direction (about
  /// 5 W/(m/s) against a true net curvature of 0.2 at 10 m/s on the paper's
  /// parameters), so near the energy-optimal path each round removes only
  /// ~5 % of the remaining lateral error.
  kInducedSca,
};

/// "exact", "induced_sca".
std::string ToString(PropulsionSurrogate surrogate);

struct TrajectoryBlockOptions {
  int max_sca_iterations{20};  ///< linearize-solve rounds (each one IPOPT solve), >= 1
  double tolerance{1e-8};      ///< stop when an accepted round gains no more than this [bit/Hz/J], >= 0
  /// Max move of a waypoint per round [m], > 0: the radius of the first
  /// round and the cap when it grows again (x2 after a full step that reached
  /// it); it shrinks to what was accepted after a backtracked step, and below
  /// the shortest trial after a rejected one. The block ends once it falls
  /// under 1e-3 of this value.
  double trust_region_m{20.0};
  int ipopt_max_iterations{200};  ///< per solve, >= 1
  double ipopt_tolerance{1e-9};   ///< IPOPT tol, > 0
  PropulsionSurrogate propulsion{PropulsionSurrogate::kExact};
  /// Score each trial with the beams carried along (planners/ao/beam_transport.hpp)
  /// instead of the raw vectors held fixed; the AO planners turn it on.
  bool transport_beams{false};
  /// Start every round after the first from the previous round's IPOPT
  /// multipliers (a warm start; the first round of each call is cold).
  bool ipopt_warm_start{true};
  /// NlpOptions::mumps_scaling of the rounds: 0 (none) for these
  /// well-scaled rows, 77 to let MUMPS choose (IPOPT's default).
  int mumps_scaling{0};

  /// @throws std::invalid_argument naming every bad field.
  /// The rules, for Validate() and for a struct that nests this one.
  void Check(const FieldChecker& c) const;
  void Validate() const;
};

struct TrajectoryBlockReport {
  bool ok{true};       ///< false if an IPOPT solve failed (the last accepted trajectory is kept)
  std::string status;  ///< "ok" or IPOPT's status text
  int ipopt_solves{0};
  int ipopt_iterations{0};  ///< IPOPT iterations over all solves
  int sca_iterations{0};
};

/// Returns `plan` with new waypoints q[1..N-1] (and, with transport_beams,
/// the beams carried to them) (q[0] = q_I, q[N] = q_F, every
/// z, the angles and the beams untouched; every step within V_max dt, or
/// within the input's own step where that was longer by round-off). The
/// result's SEE by `objective` is never below the input's. An IPOPT failure
/// ends the block with report->ok = false and IPOPT's status name (e.g.
/// "Maximum_Iterations_Exceeded") in report->status; the last accepted plan
/// is returned.
/// @throws std::invalid_argument for bad options; std::logic_error (a
///   caller's bug) for an input plan that FindPlanViolations rejects.
Plan OptimizeTrajectory(const SlotScorer& scorer, const Plan& plan, const TrajectoryBlockOptions& options,
                        PlanObjective& objective, TrajectoryBlockReport* report = nullptr);
/// The same by the paper's bound (BoundObjective). With another objective
/// the surrogate is still the bound's model; `objective` accepts the steps.
Plan OptimizeTrajectory(const SlotScorer& scorer, const Plan& plan, const TrajectoryBlockOptions& options,
                        TrajectoryBlockReport* report = nullptr);

}  // namespace uavsec
