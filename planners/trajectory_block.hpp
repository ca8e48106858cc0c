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
/// and each convex subproblem is solved by IPOPT (planners/ipopt_nlp.hpp).
/// The array gains |g^H w|^2 are held at the current trajectory's values (the
/// paper does the same); a trust region keeps the step where that holds.

#include <string>

#include "models/plan.hpp"
#include "models/slot_scorer.hpp"

namespace uavsec {

struct TrajectoryBlockOptions {
  int max_sca_iterations{20};        ///< linearize-solve rounds (each one IPOPT solve)
  double tolerance{1e-8};            ///< stop when the SEE gains less than this [bit/Hz/J]
  double trust_region_m{20.0};       ///< max move of a waypoint per round (shrunk on rejection)
  int ipopt_max_iterations{200};
  double ipopt_tolerance{1e-9};

  /// @throws std::invalid_argument naming every bad field.
  void Validate() const;
};

struct TrajectoryBlockReport {
  bool ok{true};        ///< false if an IPOPT solve failed (the last accepted trajectory is kept)
  std::string status;   ///< "ok" or IPOPT's status text
  int ipopt_solves{0};
  int sca_iterations{0};
};

/// Returns `plan` with new waypoints q[1..N-1] (q[0] = q_I, q[N] = q_F and
/// z = H_J untouched; every step within V_max dt exactly). The result's SEE
/// by the bound is never below the input's.
Plan OptimizeTrajectory(const SlotScorer& scorer, const Plan& plan, const TrajectoryBlockOptions& options,
                        TrajectoryBlockReport* report = nullptr);

}  // namespace uavsec
