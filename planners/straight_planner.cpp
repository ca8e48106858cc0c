#include "planners/straight_planner.hpp"

#include <stdexcept>

#include "models/array_response.hpp"
#include "models/channel.hpp"
#include "models/rotation.hpp"
#include "planners/direct_path.hpp"

namespace uavsec {

StraightPlannerOptions StraightPlannerOptions::FromOptions(const PlannerOptions& options) {
  StraightPlannerOptions out;
  for (const auto& [key, value] : options) {
    if (key != "beam") throw std::invalid_argument("unknown option '" + key + "' (valid: beam=zero|eve)");
    if (value == "zero") {
      out.beam = Beam::kZero;
    } else if (value == "eve") {
      out.beam = Beam::kEve;
    } else {
      throw std::invalid_argument("option beam=" + value + " (valid: zero, eve)");
    }
  }
  return out;
}

std::unique_ptr<Planner> StraightPlanner::Make(const PlannerOptions& options) {
  return std::make_unique<StraightPlanner>(StraightPlannerOptions::FromOptions(options));
}

Eigen::VectorXcd EveMrtBeam(const Scenario& s, const Eigen::Vector3d& q_J_m, const Eigen::Vector3d& phi_rad) {
  const Eigen::Vector3d u = DirectionInArray(ArrayOrientation(phi_rad), q_J_m, s.eve.nominal_position_m);
  return MrtBeam(UniformPlanarArray(s.jammer.nx, s.jammer.ny).Response(u.x(), u.y()));
}

void StraightPlanner::DoStart(const World& world) {
  const Scenario& scenario = world.scenario();
  plan_ = DirectPathPlan(scenario);
  if (options_.beam == StraightPlannerOptions::Beam::kEve) {
    for (int n = 1; n <= plan_.num_slots(); ++n) {
      plan_.rows[n].w = EveMrtBeam(scenario, plan_.rows[n].q_m, plan_.rows[n].phi_rad);
    }
  }
}

SlotCommand StraightPlanner::DoCommand(const Observation& observation) {
  const PlanRow& row = plan_.rows.at(observation.slot);
  return {row.q_m, row.phi_rad, row.w};
}

}  // namespace uavsec
