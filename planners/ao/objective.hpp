#pragma once
/// @file
/// What an AO planner maximizes, as an object the loop asks for a plan's
/// score (OMPL's OptimizationObjective is the model): the mission's SEE with
/// each slot's eve rate taken
///   - by the paper's eq. 8 bound (BoundObjective, `objective=bound`), or
///   - as the maximum over the whole uncertainty disk (WorstObjective,
///     `objective=worst`), found by the worst-case search (models/worst_case.hpp)
///     and reported with where the worst eve stands, which the robust block
///     keeps as its cutting planes.
/// Both return a BoundScore whose slots' `rate_eve_bound_bps_per_hz` holds the
/// objective's eve rate and whose secrecy and SEE follow from it, so the AO
/// loop's acceptance test and history read the same fields for either.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "models/plan.hpp"
#include "models/see_bound.hpp"
#include "models/slot_scorer.hpp"
#include "models/worst_case.hpp"

namespace uavsec {

enum class ObjectiveKind { kBound, kWorst };

/// "bound", "worst".
std::string ToString(ObjectiveKind kind);
/// @throws std::invalid_argument naming the allowed values.
ObjectiveKind ParseObjectiveKind(const std::string& text);

class PlanObjective {
 public:
  virtual ~PlanObjective() = default;
  virtual ObjectiveKind kind() const = 0;
  /// Every slot and the totals under this objective. Not const: the worst
  /// case keeps a search workspace (one objective per thread).
  virtual BoundScore Score(const Plan& plan) = 0;
  /// One slot's terms (slot n: rows n - 1 and n) under this objective, for
  /// a block that rescores only the slots a change touches (the angle
  /// block's finite differences). Does not touch last_eve_positions_m().
  virtual SlotBoundTerms ScoreSlot(const PlanRow& previous, const PlanRow& row) = 0;
  /// Where slot n's eve rate of the last Score() was attained
  /// (positions[n - 1], ground plane); empty for the bound, which has none.
  const std::vector<Eigen::Vector2d>& last_eve_positions_m() const { return positions_; }
  /// Other peaks of slot n's eve rate seen by the last Score()
  /// (WorstCaseSearch::HotSpots; empty for the bound).
  const std::vector<std::vector<Eigen::Vector2d>>& last_hot_spots_m() const { return hot_spots_; }

 protected:
  std::vector<Eigen::Vector2d> positions_;
  std::vector<std::vector<Eigen::Vector2d>> hot_spots_;
};

/// The paper's bound: ScorePlanByBound, to the last digit.
class BoundObjective final : public PlanObjective {
 public:
  explicit BoundObjective(const SlotScorer& scorer) : scorer_(scorer) {}
  ObjectiveKind kind() const override { return ObjectiveKind::kBound; }
  BoundScore Score(const Plan& plan) override;
  SlotBoundTerms ScoreSlot(const PlanRow& previous, const PlanRow& row) override;

 private:
  const SlotScorer& scorer_;
};

/// The true worst case over the disk (the search `uavsec eval` reports).
class WorstObjective final : public PlanObjective {
 public:
  explicit WorstObjective(const SlotScorer& scorer, WorstCaseOptions options = {});
  ObjectiveKind kind() const override { return ObjectiveKind::kWorst; }
  BoundScore Score(const Plan& plan) override;
  SlotBoundTerms ScoreSlot(const PlanRow& previous, const PlanRow& row) override;

 private:
  // The slot's eve rate by the search in place of the bound's (the user
  // rate and energies stay the bound's: the same functions the evaluator uses).
  WorstCaseResult ReplaceEveRate(const PlanRow& row, SlotBoundTerms& terms);

  const SlotScorer& scorer_;
  WorstCaseSearch search_;
};

}  // namespace uavsec
