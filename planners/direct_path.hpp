#pragma once
/// @file
/// The direct-path plan: a straight line from q_I to q_F at constant speed,
/// the panel held at the scenario's initial orientation, no jamming. It is
/// feasible for every valid scenario (|q_F - q_I| <= V_max T is a scenario
/// rule) and is the baseline every other planner must beat.

#include "models/plan.hpp"
#include "models/scenario.hpp"

namespace uavsec {

/// @throws std::invalid_argument if `scenario` is invalid.
Plan DirectPathPlan(const Scenario& scenario);

}  // namespace uavsec
