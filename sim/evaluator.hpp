#pragma once
/// @file
/// The secrecy-energy evaluator: validates a plan, then scores every slot by
/// the paper's bound and by the true worst case over the eve disk, and sums
/// energy and secrecy into the secrecy energy efficiency (paper eq. 13).

#include <optional>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "models/energy.hpp"
#include "models/validation.hpp"
#include "models/plan.hpp"
#include "models/scenario.hpp"
#include "models/slot_scorer.hpp"
#include "models/worst_case.hpp"
#include "models/worst_case_certificate.hpp"

namespace uavsec {

/// Everything reported for slot n = 1..N (conventions: slot n uses q[n],
/// phi[n], w[n]; its speed is |q[n] - q[n-1]| / dt).
struct SlotMetrics {
  int n{0};
  double t_s{0.0};
  double speed_mps{0.0};
  double propulsion_power_w{0.0};
  double propulsion_energy_j{0.0};
  double rate_user_bps_per_hz{0.0};
  double rate_eve_bound_bps_per_hz{0.0};
  double rate_eve_worst_bps_per_hz{0.0};
  Eigen::Vector2d worst_eve_position_m{Eigen::Vector2d::Zero()};  ///< (x, y); z = 0
  double secrecy_rate_bound_bps_per_hz{0.0};
  double secrecy_rate_worst_bps_per_hz{0.0};
  MaRotationStep rotation;  ///< dphi, t_MA, P_MA, E_MA
  double transmit_energy_j{0.0};
  int worst_case_evaluations{0};
  int jamming_zeros{0};
  /// With EvaluatorOptions::certify: a proven upper bound of the eve rate
  /// over the whole disk (models/worst_case_certificate.hpp), else NaN;
  /// rate_eve_worst is then the larger of the search's point and the
  /// certificate's best point (both attained).
  double rate_eve_certified_bps_per_hz{0.0};
  double secrecy_rate_certified_bps_per_hz{0.0};  ///< max(0, r_u - r_e,certified): proven
  bool certified{false};       ///< the bound is within the gap of an attained point
  long certificate_cells{0};   ///< the branch and bound's work
};

struct EvaluationTotals : EnergyTotals {
  double secrecy_bound_bit_per_hz{0.0};  ///< sum_n r_sec[n] dt, bound
  double secrecy_worst_bit_per_hz{0.0};  ///< sum_n r_sec[n] dt, worst case
  double see_bound_bit_per_hz_per_j{0.0};
  double see_worst_bit_per_hz_per_j{0.0};
  /// With certify: sum_n dt r_sec,certified[n] and its SEE, a proven lower
  /// bound of the worst-case SEE (NaN without certify).
  double secrecy_certified_bit_per_hz{0.0};
  double see_certified_bit_per_hz_per_j{0.0};
  int uncertified_slots{0};  ///< slots whose budget ran out before the gap was met
  /// max_n (r_e,worst[n] - r_e,bound[n]); positive means the bound is not an
  /// upper bound of the true eve rate in that slot.
  double max_worst_minus_bound_bps_per_hz{0.0};
  int max_worst_minus_bound_slot{0};
};

struct Evaluation {
  bool valid{false};
  std::vector<PlanViolation> violations;  ///< non-empty iff !valid
  /// Slots 1..N; empty when a plan is invalid. A flown path (EvaluateFlown)
  /// is always scored; the engine marks it invalid, with a "collision"
  /// violation, when it comes too close to an obstacle.
  std::vector<SlotMetrics> slots;
  EvaluationTotals totals;
};

struct EvaluatorOptions {
  bool worst_case{true};  ///< false: skip the disk search (worst = NaN)
  WorstCaseOptions worst_case_options;
  /// Also prove an upper bound of each slot's worst case (branch and bound;
  /// needs worst_case).
  bool certify{false};
  CertificateOptions certificate;
  PlanTolerances tolerances;
  /// The rules, for Validate() and for a struct that nests this one.
  void Check(const FieldChecker& c) const;
  /// @throws std::invalid_argument naming every bad field.
  void Validate() const;
};

/// Thread safety: Evaluate() is const and may run concurrently on different
/// plans; each call copies the search prototype for its own workspace.
class Evaluator {
 public:
  explicit Evaluator(const World& world, EvaluatorOptions options = {});
  Evaluator(const Evaluator&) = delete;  // search_ refers to scorer_
  Evaluator& operator=(const Evaluator&) = delete;

  const SlotScorer& scorer() const { return scorer_; }
  const EvaluatorOptions& options() const { return options_; }

  /// Validates `plan` first; an invalid plan gets its violations and no score.
  Evaluation Evaluate(const Plan& plan) const;

  /// Scores the states a UAV actually reached (the engine's flown path),
  /// with the propulsion energy of each slot integrated along it instead of
  /// the slot model. No plan rules are checked: a flown path may miss q_F by
  /// its tracking error. @throws std::logic_error (a bug: never std::invalid_argument) on a shape mismatch.
  Evaluation EvaluateFlown(const Plan& flown, const std::vector<double>& propulsion_energy_j) const;

 private:
  void Score(const Plan& plan, const std::vector<double>* propulsion_energy_j, Evaluation& ev) const;

  SlotScorer scorer_;
  EvaluatorOptions options_;
  std::optional<WorstCaseSearch> search_;  // prototype (if worst_case); Evaluate() works on a copy
  std::optional<WorstCaseCertifier> certifier_;  // if certify; const, shared
};

}  // namespace uavsec
