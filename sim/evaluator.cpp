#include "sim/evaluator.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "models/rates.hpp"
#include "models/see_bound.hpp"

namespace uavsec {

Evaluator::Evaluator(const World& world, EvaluatorOptions options)
    : scorer_(world), options_((options.Validate(), options)) {
  if (options_.worst_case) search_.emplace(scorer_, options_.worst_case_options);
  if (options_.certify) certifier_.emplace(scorer_, options_.certificate);
}

Evaluation Evaluator::Evaluate(const Plan& plan) const {
  Evaluation ev;
  ev.violations = FindPlanViolations(scorer_.world(), plan, options_.tolerances);
  ev.valid = ev.violations.empty();
  if (!ev.valid) return ev;
  Score(plan, nullptr, ev);
  return ev;
}

void EvaluatorOptions::Check(const FieldChecker& c) const {
  worst_case_options.Check(c.Nested("worst_case_options"));
  certificate.Check(c.Nested("certificate"));
  tolerances.Check(c.Nested("tolerances"));
  c.Require(!certify || worst_case, "certify", "true", "needs worst_case (the certificate starts from the search)");
}

void EvaluatorOptions::Validate() const { ValidateByCheck("EvaluatorOptions", *this); }

Evaluation Evaluator::EvaluateFlown(const Plan& flown, const std::vector<double>& propulsion_energy_j) const {
  const Scenario& s = scorer_.scenario();
  if (flown.num_slots() != s.mission.num_slots || static_cast<int>(propulsion_energy_j.size()) != s.mission.num_slots) {
    // The engine's bug, not the user's input: a logic_error (exit 1, not 2).
    throw std::logic_error("Evaluator::EvaluateFlown: need N + 1 states and N slot energies");
  }
  Evaluation ev;
  ev.valid = true;
  Score(flown, &propulsion_energy_j, ev);
  return ev;
}

void Evaluator::Score(const Plan& plan, const std::vector<double>* propulsion_energy_j, Evaluation& ev) const {
  const Scenario& s = scorer_.scenario();

  const double dt = s.dt_s();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::optional<WorstCaseSearch> search = search_;
  EvaluationTotals& tot = ev.totals;
  tot.max_worst_minus_bound_bps_per_hz = -std::numeric_limits<double>::infinity();
  ev.slots.reserve(plan.num_slots());
  for (int n = 1; n <= plan.num_slots(); ++n) {
    const PlanRow& row = plan.rows[n];
    const PlanRow& prev = plan.rows[n - 1];
    SlotMetrics m;
    m.n = n;
    m.t_s = n * dt;  // nominal; the plan's t is validated to within 1e-6 s of it
    m.speed_mps = (row.q_m - prev.q_m).norm() / dt;
    // The bound's terms come from the planners' objective function, so the
    // two can never disagree.
    const SlotBoundTerms bound = ScoreSlotByBound(scorer_, prev, row);
    if (propulsion_energy_j) {
      // Flown: the energy integrated along the real trajectory, its mean power.
      m.propulsion_energy_j = (*propulsion_energy_j)[n - 1];
    } else {
      m.propulsion_energy_j = bound.propulsion_energy_j;
    }
    m.propulsion_power_w = m.propulsion_energy_j / dt;
    m.rotation = RotateArray(s.ma_rotation, prev.phi_rad, row.phi_rad);
    m.transmit_energy_j = bound.transmit_energy_j;
    m.rate_user_bps_per_hz = bound.rate_user_bps_per_hz;
    m.rate_eve_bound_bps_per_hz = bound.rate_eve_bound_bps_per_hz;
    m.secrecy_rate_bound_bps_per_hz = bound.secrecy_rate_bps_per_hz;
    if (options_.worst_case) {
      const SlotState slot = scorer_.PrepareSlot(row.q_m, row.phi_rad, row.w);
      const WorstCaseResult worst = search->Find(slot);
      m.rate_eve_worst_bps_per_hz = worst.rate_bps_per_hz;
      m.worst_eve_position_m = worst.position_m;
      if (certifier_) {
        const CertifiedWorstCase c = certifier_->Certify(slot, &worst);
        m.rate_eve_certified_bps_per_hz = c.upper_bound_bps_per_hz;
        m.certified = c.certified;
        m.certificate_cells = c.cells;
        m.secrecy_rate_certified_bps_per_hz = SecrecyRate_bps_per_hz(m.rate_user_bps_per_hz, c.upper_bound_bps_per_hz);
        tot.uncertified_slots += !c.certified;
        // The branch and bound evaluates points too: where one beats the
        // search's, it is the better attained worst case.
        if (c.best_found_bps_per_hz > m.rate_eve_worst_bps_per_hz) {
          m.rate_eve_worst_bps_per_hz = c.best_found_bps_per_hz;
          m.worst_eve_position_m = c.best_position_m;
        }
      } else {
        m.rate_eve_certified_bps_per_hz = m.secrecy_rate_certified_bps_per_hz = nan;
      }
      m.worst_case_evaluations = worst.evaluations;
      m.jamming_zeros = worst.jamming_zeros;
      m.secrecy_rate_worst_bps_per_hz = SecrecyRate_bps_per_hz(m.rate_user_bps_per_hz, m.rate_eve_worst_bps_per_hz);
      const double excess = m.rate_eve_worst_bps_per_hz - m.rate_eve_bound_bps_per_hz;
      if (excess > tot.max_worst_minus_bound_bps_per_hz) {
        tot.max_worst_minus_bound_bps_per_hz = excess;
        tot.max_worst_minus_bound_slot = n;
      }
    } else {
      m.rate_eve_worst_bps_per_hz = m.secrecy_rate_worst_bps_per_hz = nan;
      m.rate_eve_certified_bps_per_hz = m.secrecy_rate_certified_bps_per_hz = nan;
      m.worst_eve_position_m.setConstant(nan);
    }

    tot.Add(m.propulsion_energy_j, m.rotation.energy_j, m.transmit_energy_j);
    tot.secrecy_bound_bit_per_hz += m.secrecy_rate_bound_bps_per_hz * dt;
    tot.secrecy_worst_bit_per_hz += m.secrecy_rate_worst_bps_per_hz * dt;
    tot.secrecy_certified_bit_per_hz += m.secrecy_rate_certified_bps_per_hz * dt;
    ev.slots.push_back(m);
  }
  if (!options_.worst_case) tot.max_worst_minus_bound_bps_per_hz = nan;
  tot.see_bound_bit_per_hz_per_j = tot.secrecy_bound_bit_per_hz / tot.total_energy_j;
  tot.see_worst_bit_per_hz_per_j = tot.secrecy_worst_bit_per_hz / tot.total_energy_j;
  tot.see_certified_bit_per_hz_per_j = tot.secrecy_certified_bit_per_hz / tot.total_energy_j;
}

}  // namespace uavsec
