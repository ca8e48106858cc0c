#include "planners/ao_planner.hpp"

#include <charconv>
#include <chrono>
#include <stdexcept>

#include "models/see_bound.hpp"
#include "models/slot_scorer.hpp"
#include "planners/beam_transport.hpp"
#include "planners/direct_path.hpp"

namespace uavsec {
namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

template <typename T>
T ParseNumber(const std::string& key, const std::string& value) {
  T out{};
  const char* end = value.data() + value.size();
  const auto [ptr, ec] = std::from_chars(value.data(), end, out);
  if (ec != std::errc() || ptr != end) {
    throw std::invalid_argument("option " + key + "=" + value + " is not a number");
  }
  return out;
}

// Fills iteration k's score and iterate into `it` (block times and statuses
// are the caller's).
void Record(int k, const BoundScore& score, const Plan& plan, PlannerIteration& it) {
  it.iteration = k;
  it.see_bound_bit_per_hz_per_j = score.see_bit_per_hz_per_j;
  it.secrecy_bound_bit_per_hz = score.secrecy_bit_per_hz;
  it.propulsion_energy_j = score.propulsion_energy_j;
  it.ma_energy_j = score.ma_energy_j;
  it.transmit_energy_j = score.transmit_energy_j;
  it.total_energy_j = score.total_energy_j;
  it.plan = plan;
}

}  // namespace

void AoPlannerOptions::Check(const FieldChecker& c) const {
  c.AtLeast("max_iterations", max_iterations, 0);
  c.NonNegative("tolerance", tolerance);
  // The blocks' own rules, under their section names.
  auto nested = [&](std::string_view name, auto&& validate) {
    try {
      validate();
    } catch (const std::invalid_argument& e) {
      c.Require(false, name, "", e.what());
    }
  };
  nested("trajectory", [&] { trajectory.Validate(); });
  nested("angle", [&] { angle.Validate(); });
  nested("beam", [&] { beam.Validate(); });
}

void AoPlannerOptions::Validate() const { ValidateByCheck("AoPlannerOptions", *this); }

AoPlannerOptions AoPlannerOptions::FromOptions(const PlannerOptions& options, AoPlannerOptions o) {
  for (const auto& [key, value] : options) {
    if (key == "max_iterations") {
      o.max_iterations = ParseNumber<int>(key, value);
    } else if (key == "tolerance") {
      o.tolerance = ParseNumber<double>(key, value);
    } else if (key == "seed") {
      o.beam.seed = ParseNumber<std::uint64_t>(key, value);
    } else if (key == "draws") {
      o.beam.randomization_draws = ParseNumber<int>(key, value);
    } else if (key == "trust_region_m") {
      o.trajectory.trust_region_m = ParseNumber<double>(key, value);
    } else if (key == "trajectory_iterations") {
      o.trajectory.max_sca_iterations = ParseNumber<int>(key, value);
    } else if (key == "angle_iterations") {
      o.angle.max_iterations = ParseNumber<int>(key, value);
    } else if (key == "init_angles") {
      if (value == "initial") {
        o.init_angles = InitAngles::kInitial;
      } else if (value == "eve") {
        o.init_angles = InitAngles::kEve;
      } else {
        throw std::invalid_argument("option init_angles=" + value + " (valid: initial, eve)");
      }
    } else if (key == "beam_sca_iterations") {
      o.beam.max_sca_iterations = ParseNumber<int>(key, value);
    } else if (key == "beam_iterations") {
      o.beam.max_dinkelbach_iterations = ParseNumber<int>(key, value);
    } else {
      throw std::invalid_argument("unknown option '" + key +
                                  "' (valid: max_iterations, tolerance, seed, draws, trust_region_m, "
                                  "trajectory_iterations, angle_iterations, beam_iterations, beam_sca_iterations, "
                                  "init_angles, init)");
    }
  }
  o.Validate();
  return o;
}

AoPlanner::AoPlanner(std::string name, AoPlannerOptions options)
    : Planner(std::move(name)), options_((options.Validate(), std::move(options))) {}

std::unique_ptr<Planner> AoPlanner::MakeProposed(const PlannerOptions& options) {
  return std::make_unique<AoPlanner>("proposed", AoPlannerOptions::FromOptions(options, {}));
}

std::unique_ptr<Planner> AoPlanner::MakeEveOriented(const PlannerOptions& options) {
  AoPlannerOptions o;
  o.angles = AoPlannerOptions::Angles::kEve;
  return std::make_unique<AoPlanner>("eve-oriented", AoPlannerOptions::FromOptions(options, o));
}

std::unique_ptr<Planner> AoPlanner::MakeDirect(const PlannerOptions& options) {
  AoPlannerOptions o;
  o.optimize_trajectory = false;
  return std::make_unique<AoPlanner>("direct", AoPlannerOptions::FromOptions(options, o));
}

std::unique_ptr<Planner> AoPlanner::MakeFixedAntenna(const PlannerOptions& options) {
  AoPlannerOptions o;
  o.angles = AoPlannerOptions::Angles::kFixed;
  return std::make_unique<AoPlanner>("fixed-antenna", AoPlannerOptions::FromOptions(options, o));
}

void AoPlanner::DoStart(const Scenario& scenario) {
  using Clock = std::chrono::steady_clock;
  const SlotScorer scorer(scenario);
  iterations_.clear();

  Plan plan;
  if (initial_plan_) {
    const std::vector<PlanViolation> bad = FindPlanViolations(scenario, *initial_plan_);
    if (!bad.empty()) {
      throw std::invalid_argument("the initial plan violates the scenario's constraints:\n" + FormatViolations(bad));
    }
    plan = *initial_plan_;
  } else {
    plan = DirectPathPlan(scenario);  // zero beams, initial orientation
  }
  if (!options_.optimize_trajectory) {
    // The direct baseline flies the straight line whatever it started from.
    const Plan straight = DirectPathPlan(scenario);
    for (int n = 0; n <= plan.num_slots(); ++n) plan.rows[n].q_m = straight.rows[n].q_m;
  }
  auto set_angles = [&](Plan& p) {
    if (options_.angles == AoPlannerOptions::Angles::kEve) PointAtEve(scenario, p);
    if (options_.angles == AoPlannerOptions::Angles::kFixed) {
      for (PlanRow& r : p.rows) r.phi_rad = scenario.initial_angles_rad;
    }
  };
  set_angles(plan);
  if (!initial_plan_ && options_.angles == AoPlannerOptions::Angles::kOptimize &&
      options_.init_angles == AoPlannerOptions::InitAngles::kEve) {
    PointAtEve(scenario, plan);
  }

  BoundScore score = ScorePlanByBound(scorer, plan);
  iterations_.emplace_back();
  Record(0, score, plan, iterations_.back());

  // Accepts `candidate` if it raises the SEE (strictly: an equal SEE keeps
  // the old iterate, so a block that cannot see the objective, such as the
  // trajectory while nothing jams, does not drift).
  auto try_accept = [&](Plan candidate, std::string& status) {
    const BoundScore s = ScorePlanByBound(scorer, candidate);
    if (s.see_bit_per_hz_per_j > score.see_bit_per_hz_per_j) {
      plan = std::move(candidate);
      score = s;
      if (status.empty()) status = "accepted";
    } else if (status.empty()) {
      status = "no gain";
    }
  };

  for (int k = 1; k <= options_.max_iterations; ++k) {
    PlannerIteration it;
    const double see_before = score.see_bit_per_hz_per_j;

    auto t0 = Clock::now();
    if (options_.optimize_trajectory) {
      TrajectoryBlockReport rep;
      Plan cand = OptimizeTrajectory(scorer, plan, options_.trajectory, &rep);
      if (!rep.ok) it.trajectory_status = "failed: " + rep.status;
      // Eve pointing follows the new positions before the SEE is compared
      // (the beams carried along when the block carries them).
      const Plan moved = cand;
      set_angles(cand);
      if (options_.trajectory.transport_beams) TransportBeams(scorer, moved, cand);
      try_accept(std::move(cand), it.trajectory_status);
    } else {
      it.trajectory_status = "skipped";
    }
    it.trajectory_time_s = Seconds(t0);

    t0 = Clock::now();
    if (options_.angles == AoPlannerOptions::Angles::kOptimize) {
      AngleBlockReport rep;
      try_accept(OptimizeAngles(scorer, plan, options_.angle, &rep), it.angle_status);
    } else {
      it.angle_status = "skipped";
    }
    it.angle_time_s = Seconds(t0);

    t0 = Clock::now();
    BeamBlockReport rep;
    Plan cand = OptimizeBeams(scorer, plan, options_.beam, &rep);
    if (!rep.ok) it.beam_status = "failed: " + rep.status;
    try_accept(std::move(cand), it.beam_status);
    it.beam_time_s = Seconds(t0);

    Record(k, score, plan, it);
    iterations_.push_back(std::move(it));
    if (score.see_bit_per_hz_per_j - see_before <= options_.tolerance * score.see_bit_per_hz_per_j) break;
  }
  plan_ = std::move(plan);
}

SlotCommand AoPlanner::DoCommand(const Observation& observation) {
  const PlanRow& row = plan_.rows.at(observation.slot);
  return {row.q_m, row.phi_rad, row.w};
}

}  // namespace uavsec
