#include "models/see_bound.hpp"

#include <stdexcept>
#include <string>

#include "models/energy.hpp"
#include "models/propulsion.hpp"
#include "models/rates.hpp"

namespace uavsec {

void BoundScore::Sum(double dt_s) {
  propulsion_energy_j = ma_energy_j = transmit_energy_j = secrecy_bit_per_hz = 0.0;
  for (const SlotBoundTerms& s : slots) {
    propulsion_energy_j += s.propulsion_energy_j;
    ma_energy_j += s.ma_energy_j;
    transmit_energy_j += s.transmit_energy_j;
    secrecy_bit_per_hz += s.secrecy_rate_bps_per_hz * dt_s;
  }
  total_energy_j = propulsion_energy_j + ma_energy_j + transmit_energy_j;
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
    throw std::invalid_argument("ScorePlanByBound: plan has " + std::to_string(plan.num_slots()) +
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

}  // namespace uavsec
