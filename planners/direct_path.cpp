#include "planners/direct_path.hpp"

namespace uavsec {

Plan DirectPathPlan(const Scenario& scenario) {
  scenario.Validate();
  const int n_slots = scenario.mission.num_slots;
  const Eigen::Vector3d& q_i = scenario.mission.start_m;
  const Eigen::Vector3d& q_f = scenario.mission.end_m;
  Plan plan;
  plan.rows.resize(n_slots + 1);
  for (int n = 0; n <= n_slots; ++n) {
    PlanRow& row = plan.rows[n];
    row.t_s = n * scenario.dt_s();
    // Interpolate from both ends so q[N] is q_F exactly, not up to rounding.
    const double s = static_cast<double>(n) / n_slots;
    row.q_m = (1.0 - s) * q_i + s * q_f;
    row.phi_rad = scenario.initial_angles_rad;
    row.w = Eigen::VectorXcd::Zero(scenario.num_ma_elements());
  }
  return plan;
}

}  // namespace uavsec
