#include "planners/ao/objective.hpp"

#include <stdexcept>

#include "models/rates.hpp"

namespace uavsec {
namespace {
// Peaks kept per slot and Score() besides the worst: enough to learn a
// beam's few nulls in the disk at once, few enough to keep the rows cheap.
constexpr int kHotSpots = 6;
}  // namespace

std::string ToString(ObjectiveKind kind) { return kind == ObjectiveKind::kBound ? "bound" : "worst"; }

ObjectiveKind ParseObjectiveKind(const std::string& text) {
  if (text == "bound") return ObjectiveKind::kBound;
  if (text == "worst") return ObjectiveKind::kWorst;
  throw std::invalid_argument("objective '" + text + "' (valid: bound, worst)");
}

BoundScore BoundObjective::Score(const Plan& plan) { return ScorePlanByBound(scorer_, plan); }

SlotBoundTerms BoundObjective::ScoreSlot(const PlanRow& previous, const PlanRow& row) {
  return ScoreSlotByBound(scorer_, previous, row);
}

WorstObjective::WorstObjective(const SlotScorer& scorer, WorstCaseOptions options)
    : scorer_(scorer), search_(scorer, options) {}

BoundScore WorstObjective::Score(const Plan& plan) {
  // The bound's score supplies the user rate and the energies (the same
  // functions the evaluator uses); only the eve rate is replaced.
  BoundScore score = ScorePlanByBound(scorer_, plan);
  positions_.assign(plan.num_slots(), Eigen::Vector2d::Zero());
  hot_spots_.assign(plan.num_slots(), {});
  for (int n = 1; n <= plan.num_slots(); ++n) {
    const WorstCaseResult worst = ReplaceEveRate(plan.rows[n], score.slots[n - 1]);
    positions_[n - 1] = worst.position_m;
    hot_spots_[n - 1] = search_.HotSpots(kHotSpots);
  }
  score.Sum(scorer_.scenario().dt_s());
  return score;
}

SlotBoundTerms WorstObjective::ScoreSlot(const PlanRow& previous, const PlanRow& row) {
  SlotBoundTerms t = ScoreSlotByBound(scorer_, previous, row);
  ReplaceEveRate(row, t);
  return t;
}

WorstCaseResult WorstObjective::ReplaceEveRate(const PlanRow& row, SlotBoundTerms& terms) {
  const WorstCaseResult worst = search_.Find(scorer_.PrepareSlot(row.q_m, row.phi_rad, row.w));
  terms.rate_eve_bound_bps_per_hz = worst.rate_bps_per_hz;
  terms.secrecy_rate_bps_per_hz = SecrecyRate_bps_per_hz(terms.rate_user_bps_per_hz, worst.rate_bps_per_hz);
  return worst;
}

}  // namespace uavsec
