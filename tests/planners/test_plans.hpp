#pragma once
/// @file
/// Plans the planner tests start from.

#include "models/plan.hpp"
#include "models/scenario.hpp"
#include "planners/direct_path.hpp"
#include "planners/straight_planner.hpp"

namespace uavsec::testing {

/// The straight line with the MRT beam toward the nominal eve in every slot
/// (the `straight` planner's beam=eve plan).
inline Plan EveBeamPlan(const Scenario& s) {
  Plan plan = DirectPathPlan(s);
  for (int n = 1; n <= plan.num_slots(); ++n) plan.rows[n].w = EveMrtBeam(s, plan.rows[n].q_m, plan.rows[n].phi_rad);
  return plan;
}

}  // namespace uavsec::testing
