#pragma once
/// @file
/// The planners' objective: the secrecy energy efficiency by the paper's
/// bound (eq. 13 with r_e replaced by eq. 8's worst-case distances), slot by
/// slot, so that a block that changes one slot can rescore only that slot.
/// The evaluator scores the bound with the same function, so a planner's
/// SEE and the evaluator's agree to the last digit.

#include <vector>

#include "models/energy.hpp"
#include "models/plan.hpp"
#include "models/slot_scorer.hpp"

namespace uavsec {

/// Slot n's share of the objective (conventions: slot n uses q[n], phi[n],
/// w[n]; its speed is |q[n] - q[n-1]| / dt; its rotation is phi[n-1] -> phi[n]).
struct SlotBoundTerms {
  double rate_user_bps_per_hz{0.0};
  double rate_eve_bound_bps_per_hz{0.0};
  double secrecy_rate_bps_per_hz{0.0};  ///< max(0, r_u - r_e,bound)
  double propulsion_energy_j{0.0};
  double ma_energy_j{0.0};
  double transmit_energy_j{0.0};
  double energy_j() const { return propulsion_energy_j + ma_energy_j + transmit_energy_j; }
};

/// Totals over slots 1..N.
struct BoundScore : EnergyTotals {
  std::vector<SlotBoundTerms> slots;  ///< slots[n - 1] is slot n
  double secrecy_bit_per_hz{0.0};  ///< sum_n r_sec[n] dt
  double see_bit_per_hz_per_j{0.0};

  /// Recomputes the sums from `slots` (after a caller replaced some).
  void Sum(double dt_s);
};

/// Slot n of a plan, from its row and the row before it. Does not check the
/// plan's rules (FindPlanViolations does).
SlotBoundTerms ScoreSlotByBound(const SlotScorer& scorer, const PlanRow& previous, const PlanRow& row);

/// Every slot and the totals. @throws std::invalid_argument unless the plan
/// has N + 1 rows of the scenario's beam size.
BoundScore ScorePlanByBound(const SlotScorer& scorer, const Plan& plan);

/// A ceiling no valid plan can beat (issue 4's quality yardstick): every
/// slot's secrecy rate is at most the user's rate with no jamming at all,
/// r_u,max, and every slot costs at least min over 0 <= v <= V_max of
/// P_UAV(v) dt, so SEE <= r_u,max / min_v P_UAV(v).
struct SeeCeiling {
  double see_bit_per_hz_per_j{0.0};
  double rate_user_max_bps_per_hz{0.0};
  double min_power_w{0.0};
  double min_power_speed_mps{0.0};  ///< the v that attains it
};
SeeCeiling ComputeSeeCeiling(const SlotScorer& scorer);

}  // namespace uavsec
