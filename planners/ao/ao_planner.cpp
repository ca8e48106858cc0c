#include "planners/ao/ao_planner.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <functional>
#include <stdexcept>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "models/keep_out.hpp"
#include "models/see_bound.hpp"
#include "models/slot_scorer.hpp"
#include "planners/ao/beam_transport.hpp"
#include "planners/ao/block_guard.hpp"
#include "planners/detour_path.hpp"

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

}  // namespace

void AoPlannerOptions::Check(const FieldChecker& c) const {
  c.AtLeast("max_iterations", max_iterations, 0);
  c.AtLeast("joint_rounds", joint_rounds, 1);
  c.AtLeast("worst_iterations", worst_iterations, 0);
  c.NonNegative("tolerance", tolerance);
  // The blocks' own rules, under their section names (trajectory.trust_region_m).
  trajectory.Check(c.Nested("trajectory"));
  angle.Check(c.Nested("angle"));
  beam.Check(c.Nested("beam"));
  robust.Check(c.Nested("robust"));
  worst_case.Check(c.Nested("worst_case"));
}

void AoPlannerOptions::Validate() const { ValidateByCheck("AoPlannerOptions", *this); }

namespace {
void ParseAoOptions(const PlannerOptions& options, AoPlannerOptions& o);

// The rule of a Validate() message, without the struct and field it names:
// "... Violated constraint: must be >= 1" -> "must be >= 1" (the innermost,
// for a nested section's message).
std::string RuleOf(const std::string& message) {
  const std::string tag = "Violated constraint: ";
  const std::size_t at = message.rfind(tag);
  return at == std::string::npos ? message : message.substr(at + tag.size());
}
}  // namespace

AoPlannerOptions AoPlannerOptions::FromOptions(const PlannerOptions& options, AoPlannerOptions o) {
  const AoPlannerOptions base = o;
  ParseAoOptions(options, o);
  try {
    o.Validate();
  } catch (const std::invalid_argument&) {
    // Name the keys the user typed (robust_rounds=0), not the struct fields
    // behind them (RobustBlockOptions::max_rounds): each key alone on the
    // base options, the ones that fail with their rule.
    std::string bad;
    for (const auto& kv : options) {
      AoPlannerOptions one = base;
      PlannerOptions single{kv};
      if (const auto objective = options.find("objective"); objective != options.end()) single.insert(*objective);
      try {
        ParseAoOptions(single, one);
        one.Validate();
      } catch (const std::invalid_argument& e) {
        bad += (bad.empty() ? "" : "\n") + ("option " + kv.first + "=" + kv.second + ": " + RuleOf(e.what()));
      }
    }
    if (bad.empty()) throw;  // only a combination of keys breaks a rule: the full message
    throw std::invalid_argument(bad);
  }
  return o;
}

namespace {
void ParseAoOptions(const PlannerOptions& options, AoPlannerOptions& o) {
  using InitAngles = AoPlannerOptions::InitAngles;
  // One row per key: the documented name (docs/planners.md) and where it goes.
  using Setter = std::function<void(const std::string& key, const std::string& value)>;
  auto integer = [](int& field) -> Setter {
    return [&field](const std::string& k, const std::string& v) { field = ParseNumber<int>(k, v); };
  };
  auto real = [](double& field) -> Setter {
    return [&field](const std::string& k, const std::string& v) { field = ParseNumber<double>(k, v); };
  };
  const std::vector<std::pair<std::string, Setter>> keys = {
      {"max_iterations", integer(o.max_iterations)},
      {"objective", [&](const std::string&, const std::string& v) { o.objective = ParseObjectiveKind(v); }},
      {"tolerance", real(o.tolerance)},
      {"init_angles",
       [&](const std::string&, const std::string& v) {
         if (v == "initial") {
           o.init_angles = InitAngles::kInitial;
         } else if (v == "eve") {
           o.init_angles = InitAngles::kEve;
         } else {
           throw std::invalid_argument("option init_angles=" + v + " (valid: initial, eve)");
         }
       }},
      {"trajectory_iterations", integer(o.trajectory.max_sca_iterations)},
      {"trajectory_tolerance", real(o.trajectory.tolerance)},
      {"trust_region_m", real(o.trajectory.trust_region_m)},
      {"ipopt_max_iterations", integer(o.trajectory.ipopt_max_iterations)},
      {"ipopt_tolerance", real(o.trajectory.ipopt_tolerance)},
      {"trajectory_propulsion",
       [&](const std::string&, const std::string& v) {
         if (v == "exact") {
           o.trajectory.propulsion = PropulsionSurrogate::kExact;
         } else if (v == "induced_sca") {
           o.trajectory.propulsion = PropulsionSurrogate::kInducedSca;
         } else {
           throw std::invalid_argument("option trajectory_propulsion=" + v + " (valid: exact, induced_sca)");
         }
       }},
      {"angle_iterations", integer(o.angle.max_iterations)},
      {"angle_tolerance", real(o.angle.tolerance)},
      {"beam_iterations", integer(o.beam.max_dinkelbach_iterations)},
      {"beam_tolerance", real(o.beam.dinkelbach_tolerance)},
      {"beam_sca_iterations", integer(o.beam.max_sca_iterations)},
      {"beam_sca_tolerance", real(o.beam.sca_tolerance)},
      {"rank_one_tolerance", real(o.beam.rank_one_tolerance)},
      {"draws", integer(o.beam.randomization_draws)},
      {"beam_solver",
       [&](const std::string&, const std::string& v) {
         if (v == "csdp") {
           o.beam.solver = BeamBlockOptions::Solver::kCsdp;
         } else if (v == "barrier") {
           o.beam.solver = BeamBlockOptions::Solver::kBarrier;
         } else {
           throw std::invalid_argument("option beam_solver=" + v + " (valid: csdp, barrier)");
         }
       }},
      {"robust_rounds", integer(o.robust.max_rounds)},
      {"robust_joint_rounds", integer(o.joint_rounds)},
      {"worst_iterations", integer(o.worst_iterations)},
      {"robust_cut_tolerance", real(o.robust.cut_tolerance_bps_per_hz)},
      {"robust_trust_region_m", real(o.robust.trust_region_m)},
      {"seed",
       [&](const std::string& k, const std::string& v) { o.beam.seed = ParseNumber<std::uint64_t>(k, v); }},
  };
  for (const auto& [key, value] : options) {
    const auto row = std::find_if(keys.begin(), keys.end(), [&](const auto& r) { return r.first == key; });
    if (row == keys.end()) {
      std::string valid;
      for (const auto& r : keys) valid += (valid.empty() ? "" : ", ") + r.first;
      throw std::invalid_argument("unknown option '" + key + "' (valid: " + valid +
                                  "; and init=PLAN.csv, read by the command line)");
    }
    row->second(key, value);
  }
  // The worst-case loop's keys do nothing by the bound: say so rather than ignore them.
  if (o.objective == ObjectiveKind::kBound) {
    for (const auto& [key, value] : options) {
      if (key == "worst_iterations" || key.rfind("robust_", 0) == 0) {
        throw std::invalid_argument("option " + key + "=" + value + " applies only with objective=worst");
      }
    }
  }
}
}  // namespace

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

std::unique_ptr<Planner> AoPlanner::MakeRobust(const PlannerOptions& options) {
  AoPlannerOptions o;
  o.objective = ObjectiveKind::kWorst;
  // CSDP for the beam steps: robust's outcome depends on the beam steps'
  // last digits (its rounds follow the worst case's moving argmax), and on
  // the paper scenario it ended at a worst-case SEE of 0.04339 with CSDP
  // but 0.04177 with the barrier solver (docs/performance.md). Its time is
  // the joint IPOPT rounds, so CSDP costs it little.
  o.beam.solver = BeamBlockOptions::Solver::kCsdp;
  // For the same reason its start (the AO by the bound) keeps the
  // trajectory block's cold IPOPT starts and MUMPS's own scaling: with the
  // warm start and no scaling, which move that start in its last digits,
  // robust ended at 0.04242 after 674 s instead of 0.04339 after 121 s.
  o.trajectory.ipopt_warm_start = false;
  o.trajectory.mumps_scaling = 77;
  // And its oracle keeps the refinement by differences and the double grid:
  // with the analytic refinement (the same worst cases to ~1e-12 bit/s/Hz)
  // robust ended at 0.03901 after 366 s instead of 0.04339 after 82 s (the same VM).
  o.worst_case.analytic_refinement = false;
  return std::make_unique<AoPlanner>("robust", AoPlannerOptions::FromOptions(options, o));
}

void AoPlanner::DoStart(const World& world) {
  using Clock = std::chrono::steady_clock;
  const SlotScorer scorer(world);
  const Scenario& scenario = world.scenario();
  iterations_.clear();

  Plan plan;
  if (initial_plan_) {
    const std::vector<PlanViolation> bad = FindPlanViolations(world, *initial_plan_);
    if (!bad.empty()) {
      throw std::invalid_argument("the initial plan violates the scenario's constraints:\n" + FormatViolations(bad));
    }
    plan = *initial_plan_;
  } else {
    // The straight line (zero beams, initial orientation), or around the
    // buildings in its way by the shortest collision-free path; throws,
    // saying why, if there is none within the speed limit.
    plan = DetourPathPlan(scenario, world.keep_outs());
  }
  if (!options_.optimize_trajectory) {
    // The direct baseline flies the straight line (or, in a city, the
    // shortest collision-free path) whatever it started from.
    const Plan straight = DetourPathPlan(scenario, world.keep_outs());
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

  if (options_.objective == ObjectiveKind::kWorst) {
    // The worst case's landscape is flat at zero beams (no jamming: every
    // gradient of |g^H w|^2 vanishes), so the robust loop starts from the
    // same planner's optimum by the bound (from the initial plan, if given),
    // whose beams null the user.
    AoPlannerOptions bound = options_;
    bound.objective = ObjectiveKind::kBound;
    AoPlanner start(name(), bound);
    if (initial_plan_) start.SetInitialPlan(*initial_plan_);
    start.DoStart(world);
    plan = start.plan();
    RunWorst(scorer, std::move(plan));
    return;
  }

  BoundObjective objective(scorer);
  BoundScore score = objective.Score(plan);
  iterations_.emplace_back();
  RecordIteration(0, score, plan, iterations_.back());

  // Accepts `candidate` if it raises the SEE (strictly: an equal SEE keeps
  // the old iterate, so a block that cannot see the objective, such as the
  // trajectory while nothing jams, does not drift). `failure` is the
  // block's solver failure, if any: its last accepted result may still count.
  auto try_accept = [&](Plan candidate, const std::string& failure, BlockStatus& status) {
    const BoundScore s = objective.Score(candidate);
    const bool gain = s.see_bit_per_hz_per_j > score.see_bit_per_hz_per_j;
    if (gain) {
      plan = std::move(candidate);
      score = s;
    }
    if (!failure.empty()) {
      status = BlockStatus::Failed(failure + (gain ? " (its last accepted step kept)" : ""));
    } else {
      status.outcome = gain ? BlockOutcome::kAccepted : BlockOutcome::kNoGain;
    }
  };
  // A block that throws a solver's error fails like a solver: reported, and
  // the last accepted iterate is kept; a bug propagates (block_guard.hpp).
  auto guarded = [&](BlockStatus& status, auto&& block) { RunBlockGuarded(status, block); };

  for (int k = 1; k <= options_.max_iterations; ++k) {
    PlannerIteration it;
    const double see_before = score.see_bit_per_hz_per_j;

    auto t0 = Clock::now();
    if (options_.optimize_trajectory) {
      guarded(it.trajectory_status, [&] {
        TrajectoryBlockReport rep;
        Plan cand = OptimizeTrajectory(scorer, plan, options_.trajectory, objective, &rep);
        it.trajectory_solves = rep.ipopt_solves;
        // Eve pointing follows the new positions before the SEE is compared
        // (the beams carried along when the block carries them).
        const Plan moved = cand;
        set_angles(cand);
        if (options_.trajectory.transport_beams) TransportBeams(scorer, moved, cand);
        try_accept(std::move(cand), rep.ok ? "" : rep.status, it.trajectory_status);
      });
    } else {
      it.trajectory_status.outcome = BlockOutcome::kSkipped;
    }
    it.trajectory_time_s = Seconds(t0);

    t0 = Clock::now();
    if (options_.angles == AoPlannerOptions::Angles::kOptimize) {
      guarded(it.angle_status, [&] {
        AngleBlockReport rep;
        Plan cand = OptimizeAngles(scorer, plan, options_.angle, objective, &rep);
        it.angle_steps = rep.iterations;
        try_accept(std::move(cand), "", it.angle_status);
      });
    } else {
      it.angle_status.outcome = BlockOutcome::kSkipped;
    }
    it.angle_time_s = Seconds(t0);

    t0 = Clock::now();
    guarded(it.beam_status, [&] {
      BeamBlockReport rep;
      Plan cand = OptimizeBeams(scorer, plan, options_.beam, objective, &rep);
      it.beam_sdp_solves = rep.sdp_solves;
      it.beam_rank_one = rep.rank_one_exact;
      it.beam_randomized = rep.randomized;
      try_accept(std::move(cand), rep.ok ? "" : rep.status, it.beam_status);
    });
    it.beam_time_s = Seconds(t0);

    RecordIteration(k, score, plan, it);
    iterations_.push_back(std::move(it));
    if (score.see_bit_per_hz_per_j - see_before <= options_.tolerance * score.see_bit_per_hz_per_j) break;
  }
  plan_ = std::move(plan);
}

void AoPlanner::RunWorst(const SlotScorer& scorer, Plan plan) {
  using Clock = std::chrono::steady_clock;
  const Scenario& scenario = scorer.scenario();
  WorstObjective objective(scorer, options_.worst_case);
  RobustCuts cuts;  // the eve points learned so far, kept across blocks and iterations
  BoundScore score = objective.Score(plan);
  iterations_.emplace_back();
  // The history keeps its meaning (SEE by the bound; iterations.csv adds the
  // worst case of every iterate), while acceptance goes by the worst case.
  RecordIteration(0, ScorePlanByBound(scorer, plan), plan, iterations_.back());

  // One robust block call; `repoint`: the eve-oriented baseline's angles
  // follow the new positions before the candidate is scored.
  auto robust = [&](bool positions, bool angles, bool repoint, BlockStatus& status, int& solves) {
    RunBlockGuarded(status, [&] {
      RobustBlockOptions o = options_.robust;
      o.move_positions = positions;
      o.move_angles = angles;
      if (positions || angles) o.max_rounds = options_.joint_rounds;
      RobustBlockReport rep;
      Plan cand = OptimizeRobust(scorer, plan, o, objective, &rep, &cuts);
      solves += rep.rounds;
      if (repoint) PointAtEve(scenario, cand);
      const BoundScore s = objective.Score(cand);
      const bool gain = s.see_bit_per_hz_per_j > score.see_bit_per_hz_per_j;
      if (gain) {
        plan = std::move(cand);
        score = s;
      }
      if (!rep.ok) {
        status = BlockStatus::Failed(rep.status + (gain ? " (its last accepted step kept)" : ""));
      } else {
        status.outcome = gain ? BlockOutcome::kAccepted : BlockOutcome::kNoGain;
      }
    });
  };
  const bool optimize_angles = options_.angles == AoPlannerOptions::Angles::kOptimize;
  const bool eve = options_.angles == AoPlannerOptions::Angles::kEve;
  // The beams first: with the geometry fixed each round is a convex problem
  // (cheap, and most of the gain); then the geometry with the beams.
  for (int k = 1; k <= options_.worst_iterations; ++k) {
    PlannerIteration it;
    const double see_before = score.see_bit_per_hz_per_j;
    auto t0 = Clock::now();
    robust(false, false, false, it.beam_status, it.beam_sdp_solves);
    it.beam_time_s = Seconds(t0);
    t0 = Clock::now();
    if (optimize_angles && !options_.optimize_trajectory) {
      robust(false, true, false, it.angle_status, it.angle_steps);
    } else {
      it.angle_status.outcome = optimize_angles ? BlockOutcome::kInTrajectoryBlock : BlockOutcome::kSkipped;
    }
    it.angle_time_s = Seconds(t0);
    t0 = Clock::now();
    if (options_.optimize_trajectory) {
      robust(true, optimize_angles, eve, it.trajectory_status, it.trajectory_solves);
    } else {
      it.trajectory_status.outcome = BlockOutcome::kSkipped;
    }
    it.trajectory_time_s = Seconds(t0);
    RecordIteration(k, ScorePlanByBound(scorer, plan), plan, it);
    iterations_.push_back(std::move(it));
    if (score.see_bit_per_hz_per_j - see_before <= options_.tolerance * score.see_bit_per_hz_per_j) break;
  }
  // A safety net where the loop gains little (a small disk, a solver that
  // fails): with the trajectory and the angles free, every other registered
  // AO planner's plan (by the bound, its default options, this run's seed) is
  // a plan this planner may fly too, so the answer is never below theirs by
  // the worst case. With init= the loop did not start from proposed's own
  // plan, so that one is a candidate too. On the paper and urban scenarios
  // they score half of the loop's result and are not used.
  if (options_.optimize_trajectory && options_.angles == AoPlannerOptions::Angles::kOptimize) {
    const auto t0 = Clock::now();
    std::string used;
    std::vector<std::unique_ptr<Planner> (*)(const PlannerOptions&)> others{&MakeEveOriented, &MakeDirect,
                                                                            &MakeFixedAntenna};
    if (initial_plan_) others.insert(others.begin(), &MakeProposed);
    for (const auto make : others) {
      const std::unique_ptr<Planner> made = make({});  // the registered planner, its defaults
      AoPlanner& baseline = static_cast<AoPlanner&>(*made);
      baseline.SetSeed(options_.beam.seed);
      // That planner has no plan here (it reports why when it is run
      // itself): nothing to compare with. A bug is not swallowed
      // (block_guard.hpp).
      bool planned = false;
      BlockStatus ignored;
      RunBlockGuarded(ignored, [&] {
        baseline.DoStart(scorer.world());
        planned = true;
      });
      if (!planned) continue;
      const BoundScore s = objective.Score(baseline.plan());
      if (s.see_bit_per_hz_per_j > score.see_bit_per_hz_per_j) {
        plan = baseline.plan();
        score = s;
        used = baseline.name();
      }
    }
    if (!used.empty()) {
      PlannerIteration it;
      it.trajectory_status = it.angle_status = {BlockOutcome::kNotRun, "safety net"};
      it.beam_status = {BlockOutcome::kReplaced, used};
      it.beam_time_s = Seconds(t0);
      RecordIteration(static_cast<int>(iterations_.size()), ScorePlanByBound(scorer, plan), plan, it);
      iterations_.push_back(std::move(it));
    }
  }
  plan_ = std::move(plan);
}

SlotCommand AoPlanner::DoCommand(const Observation& observation) {
  const PlanRow& row = plan_.rows.at(observation.slot);
  return {row.q_m, row.phi_rad, row.w};
}

}  // namespace uavsec
