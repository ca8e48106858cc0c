#pragma once
/// @file
/// The robust block: raises the mission's SEE by the TRUE worst case over the
/// eve's disk (WorstObjective), moving jointly the beams and, where the
/// planner allows it, the waypoints and the panel angles.
///
/// The robust problem (docs/model.md, "The robust planner"):
///
///   max  sum_n dt [r_u[n] - max_{p in Theta} r_e[n](p)]^+ / E_total
///
/// over q[1..N-1], phi[1..N], w[1..N], with the plan's rules (speed, angle
/// box and rate, |w| <= 1, keep-outs). It is solved by an exchange
/// (cutting-plane) method: each slot keeps a finite set P_n of eve points,
/// and the max over the disk is replaced by an epigraph variable t_n with
/// r_e[n](p) <= t_n for p in P_n. One round is one IPOPT solve of that NLP's
/// SCA surrogate (Dinkelbach on the ratio; the beam in its slot's own frame;
/// minorants of the rates tight at the round's start; eve rows in log form;
/// exact Hessian in the beam, differences of the analytic gradient in q and
/// phi; the map's blockage factors and the rotation energy held at the
/// current plan's values, keep-outs as separating lines) inside a trust
/// region around the current plan (a box per waypoint coordinate and angle);
/// the worst-case search (the oracle) then scores the candidate by the true
/// worst case, and its argmax and other peaks of every slot whose oracle
/// value exceeds t_n join P_n. A candidate is accepted only if its true
/// worst-case SEE is higher, so the block never lowers it. A round that adds
/// no cut and gains nothing ends a beam-only call and halves the trust
/// region of a joint one. docs/model.md derives each choice.
///
/// Why an NLP in w instead of the bound's SDR: with many kept points the
/// {user, eve} span reduction no longer holds (the beam lives in
/// span{g_u, g_e(p), p in P_n}, up to all K dimensions), and the
/// joint move of q, phi and w is what keeps the user's null while the UAV
/// moves (the bound's blocks need beam transport for that).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "models/plan.hpp"
#include "models/slot_scorer.hpp"
#include "models/validation.hpp"
#include "planners/ao/objective.hpp"

namespace uavsec {

struct RobustBlockOptions {
  bool move_positions{true};  ///< waypoints q[1..N-1] are variables
  bool move_angles{true};     ///< phi_x, phi_z of rows 1..N are variables (phi_y stays 0)
  int max_rounds{12};         ///< IPOPT solves (cutting-plane rounds) per call, >= 1
  /// Stop once no slot's oracle value exceeds its epigraph by more than this
  /// and a round gains less than `tolerance` (relative) [bit/s/Hz], > 0.
  double cut_tolerance_bps_per_hz{1e-3};
  double tolerance{1e-4};     ///< relative SEE gain below which a round counts as no progress, >= 0
  /// Kept points each slot starts with, besides the current worst point:
  /// the disk's centre and `seed_rings` rings, ring i with i * seed_points_per_ring points.
  int seed_rings{2};
  int seed_points_per_ring{6};
  double trust_region_m{20.0};     ///< max move per waypoint coordinate and round [m], > 0
  double trust_region_rad{0.3};    ///< max change per angle and round [rad], > 0
  int ipopt_max_iterations{300};   ///< per solve, >= 1
  /// IPOPT tol, > 0. Loose: a round is one SCA step whose candidate the
  /// oracle judges anyway (measured: 1e-7 costs 3x the time for the same SEE).
  double ipopt_tolerance{1e-5};

  void Check(const FieldChecker& c) const;
  /// @throws std::invalid_argument naming every bad field.
  void Validate() const;
};

struct RobustBlockReport {
  bool ok{true};        ///< false if an IPOPT solve failed (the last accepted plan is kept)
  std::string status;   ///< "ok" or "F of R IPOPT solves failed (last: <IPOPT status>)"
  int rounds{0};        ///< IPOPT solves
  int accepted{0};      ///< rounds whose candidate raised the worst-case SEE
  int kept_points{0};   ///< eve points kept at the end, all slots
  double see_initial_bit_per_hz_per_j{0.0};  ///< worst-case SEE of the input
  double see_final_bit_per_hz_per_j{0.0};    ///< worst-case SEE of the result
};

/// The kept eve points of every slot (ground positions), carried from one
/// call to the next so that an AO loop does not relearn them.
struct RobustCuts {
  std::vector<std::vector<Eigen::Vector2d>> points;  ///< points[n - 1]: slot n's
};

/// Returns `plan` improved for the worst case (never worse by `objective`,
/// which must be a WorstObjective on `scorer`).
/// @throws std::invalid_argument for bad options; std::logic_error (a
///   caller's bug) for an objective that is not the worst case or an input
///   plan that FindPlanViolations rejects.
Plan OptimizeRobust(const SlotScorer& scorer, const Plan& plan, const RobustBlockOptions& options,
                    PlanObjective& objective, RobustBlockReport* report = nullptr, RobustCuts* cuts = nullptr);

/// Test hook: the largest relative errors, over a sample of the variables,
/// of one round's analytic derivatives against central differences, at
/// `plan` with each slot's worst point and the search's other peaks kept:
/// the objective gradient and constraint Jacobian (first_order, at the
/// round's start and at a point moved away from it), and the Hessian of the
/// Lagrangian with every multiplier 0.01 at the start and away from it.
struct RobustDerivativeErrors {
  double first_order{0.0};
  double hessian_at_start{0.0};
  double hessian_away{0.0};
};
RobustDerivativeErrors RobustNlpDerivativeErrors(const SlotScorer& scorer, const Plan& plan,
                                                 const RobustBlockOptions& options);

}  // namespace uavsec
