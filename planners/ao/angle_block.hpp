#pragma once
/// @file
/// The angle block of the alternating optimization (paper Section III-B,
/// eqs. 19-22), and the angle sequences of the baselines.
///
/// With trajectory and beams fixed, the panel angles phi_x[1..N], phi_z[1..N]
/// (phi_y = 0, phi[0] the scenario's initial orientation) are raised by
/// projected gradient ascent on the SEE by the bound: the gradient by
/// central differences (eq. 20; each coordinate touches only slot n's rates
/// and the rotations into and out of slot n, so it costs two slot scorings),
/// the step projected onto the feasible set F = {|phi| <= pi/2, |phi[n] -
/// phi[n-1]| <= omega dt} (eq. 21), and its length chosen by Armijo
/// backtracking (eq. 22).

#include <string>
#include <vector>

#include "models/plan.hpp"
#include "models/slot_scorer.hpp"
#include "models/validation.hpp"
#include "planners/ao/objective.hpp"

namespace uavsec {

struct AngleBlockOptions {
  int max_iterations{30};              ///< gradient steps
  double tolerance{1e-9};              ///< stop when the SEE gains less than this [bit/Hz/J]
  double initial_step_rad{0.2};        ///< first trial step: the largest angle change it makes
  double backtrack_factor{0.5};        ///< step *= this on each Armijo failure
  int max_backtracks{20};
  double armijo_kappa{1e-4};           ///< kappa of eq. 22, in [0, 1]
  double difference_step_rad{1e-6};    ///< central-difference step of eq. 20
  /// Score each trial with the beams carried along (planners/ao/beam_transport.hpp)
  /// instead of the raw vectors held fixed; the AO planners turn it on.
  bool transport_beams{false};

  void Check(const FieldChecker& c) const;
  /// @throws std::invalid_argument naming every bad field.
  void Validate() const;
};

struct AngleBlockReport {
  int iterations{0};
  int evaluations{0};  ///< slot scorings
  std::string status;  ///< "converged", "iteration cap", "no ascent step"
};

/// Returns `plan` with new angles in rows 1..N (and, with transport_beams,
/// the beams carried to them); positions are not touched. The SEE by
/// `objective` never drops (Armijo accepts only ascent; its finite
/// differences rescore the two slots an angle touches, by
/// PlanObjective::ScoreSlot).
Plan OptimizeAngles(const SlotScorer& scorer, const Plan& plan, const AngleBlockOptions& options,
                    PlanObjective& objective, AngleBlockReport* report = nullptr);
/// The same by the paper's bound (BoundObjective).
Plan OptimizeAngles(const SlotScorer& scorer, const Plan& plan, const AngleBlockOptions& options,
                    AngleBlockReport* report = nullptr);

/// The Euclidean projection of one angle sequence a[1..N] onto
/// {|a[n]| <= limit, |a[n] - a[n-1]| <= max_step} with a[0] = start fixed,
/// by Dykstra's alternating projections onto three sets whose projections
/// are closed-form: the box, and the step constraints of odd and of even n
/// (each a set of disjoint pairs). `a` holds a[1..N].
/// @throws std::logic_error (a caller's bug) if start lies outside the box or max_step < 0.
std::vector<double> ProjectAngleSequence(const std::vector<double>& a, double start, double limit_rad,
                                         double max_step_rad);

/// Projects rows 1..N's phi_x and phi_z onto the scenario's feasible set
/// (phi_y set to 0).
void ProjectPlanAngles(const Scenario& scenario, Plan& plan);

/// The eve-oriented baseline's angles: the boresight at the nominal eve from
/// every q[n] (BoresightAngles), projected onto the rate limit where the
/// pointing would turn faster than omega.
void PointAtEve(const Scenario& scenario, Plan& plan);

}  // namespace uavsec
