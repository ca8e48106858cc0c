#pragma once
/// @file
/// `straight`: the straight line q_I -> q_F at constant speed
/// (DirectPathPlan), angles held at the initial orientation, and a beam that
/// is either zero (option beam=zero, the default) or, with beam=eve, the MRT
/// beam toward the nominal eve at full power (|w| = 1). No optimization at
/// all: the floor of the comparison (the `direct` baseline optimizes angles
/// and beam on the same line, planners/ao/ao_planner.hpp).

#include <memory>

#include "models/plan.hpp"
#include "planners/planner.hpp"

namespace uavsec {

struct StraightPlannerOptions {
  enum class Beam { kZero, kEve };
  Beam beam{Beam::kZero};

  /// @throws std::invalid_argument on an unknown key or value.
  static StraightPlannerOptions FromOptions(const PlannerOptions& options);
};

class StraightPlanner final : public Planner {
 public:
  explicit StraightPlanner(StraightPlannerOptions options = {}) : Planner("straight"), options_(options) {}

  static std::unique_ptr<Planner> Make(const PlannerOptions& options);

 private:
  void DoStart(const World& world) override;
  SlotCommand DoCommand(const Observation& observation) override;

  StraightPlannerOptions options_;
  Plan plan_;
};

/// The MRT jamming beam toward the nominal eve seen from q_J with the panel
/// at phi: w = g(u) / |g(u)|, u the eve direction in the array frame.
Eigen::VectorXcd EveMrtBeam(const Scenario& scenario, const Eigen::Vector3d& q_J_m, const Eigen::Vector3d& phi_rad);

}  // namespace uavsec
