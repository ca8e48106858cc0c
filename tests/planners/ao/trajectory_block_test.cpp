#include "planners/ao/trajectory_block.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/propulsion.hpp"
#include "models/see_bound.hpp"
#include "planners/direct_path.hpp"
#include "planners/straight_planner.hpp"
#include "tests/models/expect_bug.hpp"

namespace uavsec {
namespace {

// The straight line bent sideways by amplitude * sin(pi n / N): still valid
// on the paper scenario (steps ~10.2 m < V_max dt = 15 m), same endpoints.
Plan BentPath(const Scenario& s, double amplitude_m) {
  Plan plan = DirectPathPlan(s);
  const int n_slots = plan.num_slots();
  for (int n = 1; n < n_slots; ++n) plan.rows[n].q_m.y() += amplitude_m * std::sin(std::numbers::pi * n / n_slots);
  return plan;
}

// On the paper scenario the bound's eve (50 m closer to the BS than its
// nominal spot) hears the BS better than the user does, so without jamming
// the SEE is 0 for every path. With the nominal eve moved far away (500 m
// from the BS) the zero-beam secrecy rate is positive and the SEE is
// maximized by minimizing the propulsion energy alone.
Scenario FarEveScenario() {
  Scenario s = PaperScenario();
  s.eve.nominal_position_m = {300.0, 400.0, 0.0};
  return s;
}

// The MRT jamming beam toward the nominal eve at |w| = 0.5 in every slot.
Plan WithEveBeam(const Scenario& s, Plan plan) {
  for (int n = 1; n <= plan.num_slots(); ++n) {
    plan.rows[n].w = 0.5 * EveMrtBeam(s, plan.rows[n].q_m, plan.rows[n].phi_rad);
  }
  return plan;
}

double MaxDistance_m(const Plan& a, const Plan& b) {
  double d = 0.0;
  for (std::size_t n = 0; n < a.rows.size(); ++n) d = std::max(d, (a.rows[n].q_m - b.rows[n].q_m).norm());
  return d;
}

double See(const SlotScorer& scorer, const Plan& plan) { return ScorePlanByBound(scorer, plan).see_bit_per_hz_per_j; }

void ExpectValidTrajectory(const Scenario& s, const Plan& input, const Plan& out) {
  EXPECT_TRUE(FindPlanViolations(MakeWorld(s), out).empty()) << FormatViolations(FindPlanViolations(MakeWorld(s), out));
  const int n_slots = out.num_slots();
  EXPECT_EQ(out.rows[0].q_m, s.mission.start_m);  // exactly: the endpoints are not variables
  EXPECT_EQ(out.rows[n_slots].q_m, s.mission.end_m);
  for (int n = 0; n <= n_slots; ++n) {
    EXPECT_EQ(out.rows[n].q_m.z(), s.mission.altitude_m) << "row " << n;
    EXPECT_EQ(out.rows[n].phi_rad, input.rows[n].phi_rad) << "row " << n;  // angles and beams untouched
    EXPECT_EQ(out.rows[n].w, input.rows[n].w) << "row " << n;
    EXPECT_EQ(out.rows[n].t_s, input.rows[n].t_s) << "row " << n;
    if (n > 0) {
      EXPECT_LE((out.rows[n].q_m - out.rows[n - 1].q_m).norm(), s.mission.max_speed_mps * s.dt_s()) << "row " << n;
    }
  }
}

TEST(TrajectoryBlock, DefaultOptionsValidate) {
  EXPECT_NO_THROW(TrajectoryBlockOptions{}.Validate());
  EXPECT_EQ(ToString(PropulsionSurrogate::kExact), "exact");
  EXPECT_EQ(ToString(PropulsionSurrogate::kInducedSca), "induced_sca");
}

TEST(TrajectoryBlock, BadOptionsAreNamed) {
  TrajectoryBlockOptions o;
  o.max_sca_iterations = 0;
  o.trust_region_m = -1.0;
  o.tolerance = std::nan("");
  o.ipopt_tolerance = 0.0;
  o.ipopt_max_iterations = 0;
  try {
    o.Validate();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const char* part : {"TrajectoryBlockOptions::max_sca_iterations = 0", "trust_region_m = -1", "tolerance = nan",
                             "ipopt_tolerance = 0", "ipopt_max_iterations = 0"}) {
      EXPECT_NE(what.find(part), std::string::npos) << part << " missing in: " << what;
    }
  }
  const SlotScorer scorer(MakeWorld(PaperScenario()));
  EXPECT_THROW(OptimizeTrajectory(scorer, DirectPathPlan(PaperScenario()), o), std::invalid_argument);
}

TEST(TrajectoryBlock, InvalidInputPlanThrows) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  Plan plan = DirectPathPlan(s);
  plan.rows[3].q_m.x() += 20.0;  // steps of ~20 m > V_max dt
  // The AO loop hands the block valid plans only: an invalid one is a bug.
  test_support::ExpectBug([&] { OptimizeTrajectory(scorer, plan, {}); });
}

// Why the straight constant-speed line is the optimum without jamming: with
// w = 0 the rates do not depend on q, so max SEE = min E_prop =
// sum_n P_UAV(v[n]) dt. Let vbar = |q_F - q_I| / T = 10 m/s and
// l(v) = P(vbar) + P'(vbar) (v - vbar) the tangent of P_UAV at vbar. If
// P >= l on [0, V_max] (P is not convex near hover, but lies above this
// tangent) and P'(vbar) > 0, then for every feasible path
//   sum P(v[n]) >= sum l(v[n]) = N P(vbar) + P'(vbar) (sum v[n] - N vbar) >= N P(vbar),
// since sum v[n] dt = path length >= |q_F - q_I| = N vbar dt; equality needs
// every v[n] = vbar (P > l elsewhere) on a straight path: Jensen's argument
// for the convex minorant of P. Checked numerically here.
TEST(TrajectoryBlock, StraightLineIsTheMinimumEnergyPathOnThePaperScenario) {
  const Scenario s = PaperScenario();
  const PropulsionParams& p = s.propulsion;
  const double vbar = (s.mission.end_m - s.mission.start_m).norm() / s.mission.flight_time_s;
  const double h = 1e-4;
  const double slope = (PropulsionPower_w(p, vbar + h) - PropulsionPower_w(p, vbar - h)) / (2 * h);
  EXPECT_GT(slope, 0.1);  // 0.205 W/(m/s): vbar lies just past the min-power speed (~9.9 m/s)
  for (double v = 0.0; v <= s.mission.max_speed_mps; v += 0.01) {
    const double tangent = PropulsionPower_w(p, vbar) + slope * (v - vbar);
    EXPECT_GE(PropulsionPower_w(p, v) - tangent, -1e-7) << "v = " << v;
  }
}

TEST(TrajectoryBlock, WithoutJammingConvergesToTheStraightLine) {
  EXPECT_EQ(See(SlotScorer(MakeWorld(PaperScenario())), DirectPathPlan(PaperScenario())), 0.0);
  const Scenario s = FarEveScenario();
  const SlotScorer scorer(MakeWorld(s));
  const Plan straight = DirectPathPlan(s);
  const Plan bent = BentPath(s, 25.0);
  ASSERT_TRUE(FindPlanViolations(MakeWorld(s), bent).empty());
  ASSERT_GT(See(scorer, straight), 0.0);  // the bound's secrecy rate is positive without jamming

  TrajectoryBlockOptions o;
  o.tolerance = 0.0;  // the last rounds gain ~1e-12 bit/Hz/J: the energy is flat near the optimum
  TrajectoryBlockReport report;
  const Plan out = OptimizeTrajectory(scorer, bent, o, &report);
  EXPECT_TRUE(report.ok) << report.status;
  EXPECT_EQ(report.status, "ok");
  EXPECT_LT(MaxDistance_m(out, straight), 1e-3);
  EXPECT_GE(See(scorer, out), See(scorer, bent));
  EXPECT_NEAR(See(scorer, out), See(scorer, straight), 1e-12);
  EXPECT_GE(report.ipopt_solves, 2);  // 25 m with a 20 m trust region takes two rounds
  EXPECT_EQ(report.ipopt_solves, report.sca_iterations);
  ExpectValidTrajectory(s, bent, out);
}

TEST(TrajectoryBlock, JammingRaisesTheSeeFromTheStraightLine) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  const Plan start = WithEveBeam(s, DirectPathPlan(s));
  TrajectoryBlockReport report;
  const Plan out = OptimizeTrajectory(scorer, start, {}, &report);
  EXPECT_TRUE(report.ok) << report.status;
  EXPECT_GT(See(scorer, out), See(scorer, start) * (1.0 + 1e-3));
  EXPECT_GT(MaxDistance_m(out, start), 1.0);  // it really moved
  ExpectValidTrajectory(s, start, out);
}

TEST(TrajectoryBlock, SeeNeverDecreasesAcrossRounds) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  TrajectoryBlockOptions one_round;
  one_round.max_sca_iterations = 1;
  for (const PropulsionSurrogate model : {PropulsionSurrogate::kExact, PropulsionSurrogate::kInducedSca}) {
    one_round.propulsion = model;
    Plan plan = WithEveBeam(s, BentPath(s, 20.0));
    double previous = See(scorer, plan);
    for (int round = 0; round < 6; ++round) {
      TrajectoryBlockReport report;
      plan = OptimizeTrajectory(scorer, plan, one_round, &report);
      ASSERT_TRUE(report.ok) << ToString(model) << ": " << report.status;
      const double see = See(scorer, plan);
      EXPECT_GE(see, previous) << ToString(model) << ", round " << round;
      previous = see;
      ExpectValidTrajectory(s, WithEveBeam(s, BentPath(s, 20.0)), plan);
    }
  }
}

// The warm start and MUMPS without scaling change how IPOPT gets to each
// round's optimum, not the optimum: every round is solved to ipopt_tolerance
// either way, so the block ends on the same path up to the rounds'
// accumulated solver error (measured: 3e-10 m here, the SEE equal to 12
// digits; the whole AO's plans differ by a few 1e-6 m), far below a move
// that could change the plan's meaning. The warm start does reach IPOPT: it
// changes the iteration counts. (It does not always save iterations: here
// 201 against 190 cold, each round saving the least-squares factorization
// instead; on the proposed AO's run it saves 40 of 210 factorizations.)
TEST(TrajectoryBlock, WarmStartsAndScalingChangeTheRouteNotTheResult) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  const Plan start = WithEveBeam(s, DirectPathPlan(s));
  TrajectoryBlockOptions cold;
  cold.ipopt_warm_start = false;
  cold.mumps_scaling = 77;
  TrajectoryBlockOptions warm_only = cold;
  warm_only.ipopt_warm_start = true;
  const std::vector<TrajectoryBlockOptions> settings = {cold, warm_only, TrajectoryBlockOptions{}};
  std::vector<Plan> plans;
  std::vector<TrajectoryBlockReport> reports(settings.size());
  for (std::size_t k = 0; k < settings.size(); ++k) {
    plans.push_back(OptimizeTrajectory(scorer, start, settings[k], &reports[k]));
    ASSERT_TRUE(reports[k].ok) << k << ": " << reports[k].status;
    ExpectValidTrajectory(s, start, plans[k]);
  }
  ASSERT_GE(reports[0].sca_iterations, 2);  // a second round, which starts warm
  EXPECT_NE(reports[1].ipopt_iterations, reports[0].ipopt_iterations);
  for (std::size_t k = 1; k < settings.size(); ++k) {
    std::printf("[ warm start ] setting %zu: max waypoint difference %.3g m, SEE %.12g vs %.12g cold, IPOPT "
                "iterations %d vs %d\n",
                k, MaxDistance_m(plans[0], plans[k]), See(scorer, plans[k]), See(scorer, plans[0]),
                reports[k].ipopt_iterations, reports[0].ipopt_iterations);
    EXPECT_EQ(reports[k].sca_iterations, reports[0].sca_iterations) << k;
    EXPECT_LT(MaxDistance_m(plans[0], plans[k]), 1e-6) << k;
    EXPECT_NEAR(See(scorer, plans[k]), See(scorer, plans[0]), 1e-10 * See(scorer, plans[0])) << k;
  }
  // The fields are checked like the rest.
  TrajectoryBlockOptions bad;
  bad.mumps_scaling = 5;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

TEST(TrajectoryBlock, InducedScaSurrogateAlsoApproachesTheStraightLine) {
  // The paper's conservative chi-surrogate converges slowly near the optimum
  // (see PropulsionSurrogate::kInducedSca), but every round must lower the
  // energy and keep the plan valid.
  const Scenario s = FarEveScenario();
  const SlotScorer scorer(MakeWorld(s));
  const Plan straight = DirectPathPlan(s);
  const Plan bent = BentPath(s, 25.0);
  TrajectoryBlockOptions o;
  o.propulsion = PropulsionSurrogate::kInducedSca;
  o.tolerance = 0.0;
  TrajectoryBlockReport report;
  const Plan out = OptimizeTrajectory(scorer, bent, o, &report);
  EXPECT_TRUE(report.ok) << report.status;
  EXPECT_GT(See(scorer, out), See(scorer, bent));
  EXPECT_LT(MaxDistance_m(out, straight), MaxDistance_m(bent, straight));
  ExpectValidTrajectory(s, bent, out);
}

TEST(TrajectoryBlock, SolverFailureIsReportedAndKeepsTheInput) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  const Plan start = WithEveBeam(s, DirectPathPlan(s));
  TrajectoryBlockOptions o;
  o.ipopt_max_iterations = 1;
  TrajectoryBlockReport report;
  const Plan out = OptimizeTrajectory(scorer, start, o, &report);
  EXPECT_FALSE(report.ok);
  EXPECT_EQ(report.status, "Maximum_Iterations_Exceeded");
  EXPECT_EQ(report.ipopt_solves, 1);
  EXPECT_GE(See(scorer, out), See(scorer, start));
  EXPECT_EQ(MaxDistance_m(out, start), 0.0);  // the first round failed: nothing was accepted
}

}  // namespace
}  // namespace uavsec
