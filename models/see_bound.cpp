#include "models/see_bound.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "models/energy.hpp"
#include "models/propulsion.hpp"
#include "models/rates.hpp"

namespace uavsec {

void BoundScore::Sum(double dt_s) {
  static_cast<EnergyTotals&>(*this) = {};
  secrecy_bit_per_hz = 0.0;
  for (const SlotBoundTerms& s : slots) {
    Add(s.propulsion_energy_j, s.ma_energy_j, s.transmit_energy_j);
    secrecy_bit_per_hz += s.secrecy_rate_bps_per_hz * dt_s;
  }
  see_bit_per_hz_per_j = secrecy_bit_per_hz / total_energy_j;
}

SlotBoundTerms ScoreSlotByBound(const SlotScorer& scorer, const PlanRow& previous, const PlanRow& row) {
  const Scenario& s = scorer.scenario();
  const double dt = s.dt_s();
  SlotBoundTerms t;
  const SlotState slot = scorer.PrepareSlot(row.q_m, row.phi_rad, row.w);
  t.rate_user_bps_per_hz = scorer.UserRate_bps_per_hz(slot);
  t.rate_eve_bound_bps_per_hz = scorer.EveRateBound_bps_per_hz(slot);
  t.secrecy_rate_bps_per_hz = SecrecyRate_bps_per_hz(t.rate_user_bps_per_hz, t.rate_eve_bound_bps_per_hz);
  t.propulsion_energy_j = PropulsionPower_w(s.propulsion, (row.q_m - previous.q_m).norm() / dt) * dt;
  t.ma_energy_j = RotateArray(s.ma_rotation, previous.phi_rad, row.phi_rad).energy_j;
  t.transmit_energy_j = TransmitEnergy_j(s.jammer.power_w, slot.beam_norm_sq, dt);
  return t;
}

BoundScore ScorePlanByBound(const SlotScorer& scorer, const Plan& plan) {
  const Scenario& s = scorer.scenario();
  if (plan.num_slots() != s.mission.num_slots) {
    // The caller's bug (plans are checked before scoring): logic_error, exit 1.
    throw std::logic_error("ScorePlanByBound: plan has " + std::to_string(plan.num_slots()) +
                                " slots, scenario " + std::to_string(s.mission.num_slots));
  }
  BoundScore score;
  score.slots.reserve(plan.num_slots());
  for (int n = 1; n <= plan.num_slots(); ++n) {
    score.slots.push_back(ScoreSlotByBound(scorer, plan.rows[n - 1], plan.rows[n]));
  }
  score.Sum(s.dt_s());
  return score;
}

SeeCeiling ComputeSeeCeiling(const SlotScorer& scorer) {
  const Scenario& s = scorer.scenario();
  SeeCeiling c;
  const SlotState quiet = scorer.PrepareSlot(s.mission.start_m, s.initial_angles_rad,
                                             Eigen::VectorXcd::Zero(s.num_ma_elements()));
  c.rate_user_max_bps_per_hz = scorer.UserRate_bps_per_hz(quiet);
  // P_UAV is smooth with one minimum on [0, V_max] for physical parameters,
  // but a grid first makes the search safe for any: golden section then
  // refines the best grid cell to round-off.
  const double v_max = s.mission.max_speed_mps;
  auto power = [&](double v) { return PropulsionPower_w(s.propulsion, v); };
  constexpr int kGrid = 2000;
  int best = 0;
  for (int i = 1; i <= kGrid; ++i) {
    if (power(v_max * i / kGrid) < power(v_max * best / kGrid)) best = i;
  }
  double lo = v_max * std::max(best - 1, 0) / kGrid, hi = v_max * std::min(best + 1, kGrid) / kGrid;
  const double r = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-12; ++it) {
    const double a = hi - r * (hi - lo), b = lo + r * (hi - lo);
    if (power(a) < power(b)) hi = b; else lo = a;
  }
  c.min_power_speed_mps = 0.5 * (lo + hi);
  c.min_power_w = power(c.min_power_speed_mps);
  c.see_bit_per_hz_per_j = c.rate_user_max_bps_per_hz / c.min_power_w;
  return c;
}

}  // namespace uavsec
