#include "sim/engine.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "planners/direct_path.hpp"
#include "planners/straight_planner.hpp"

namespace uavsec {
namespace {

// Replays a given plan; optionally misbehaves at one slot.
class ReplayPlanner final : public Planner {
 public:
  enum class Fault { kNone, kThrow, kNan, kTooFast, kBug };
  explicit ReplayPlanner(Plan plan, Fault fault = Fault::kNone, int at = 0)
      : Planner("replay"), plan_(std::move(plan)), fault_(fault), at_(at) {}
  std::vector<Observation> seen;

 private:
  void DoStart(const World&) override {}
  SlotCommand DoCommand(const Observation& obs) override {
    seen.push_back(obs);
    SlotCommand c{plan_.rows[obs.slot].q_m, plan_.rows[obs.slot].phi_rad, plan_.rows[obs.slot].w};
    if (obs.slot == at_) {
      if (fault_ == Fault::kThrow) throw std::runtime_error("boom");
      if (fault_ == Fault::kBug) throw std::logic_error("an invariant broke");
      if (fault_ == Fault::kNan) c.q_m.x() = std::numeric_limits<double>::quiet_NaN();
      if (fault_ == Fault::kTooFast) c.q_m.y() += 40.0;
    }
    return c;
  }
  Plan plan_;
  Fault fault_;
  int at_;
};

// A sharp turn: (-100, 0) -> (100, 120) in 20 s, then -> (300, 0) in 20 s.
Plan TurnPlan(const Scenario& s) {
  Plan p = DirectPathPlan(s);
  const Eigen::Vector3d corner(100, 120, 50);
  for (int n = 0; n <= 40; ++n) {
    const double f = n <= 20 ? n / 20.0 : (n - 20) / 20.0;
    p.rows[n].q_m = n <= 20 ? (1 - f) * s.mission.start_m + f * corner : (1 - f) * corner + f * s.mission.end_m;
  }
  return p;
}

// Flies `planner` on `s` with the worst case off (these tests are about the
// dynamics and energy, not the eve search).
RunResult Fly(const Scenario& s, Planner& planner, bool from_hover = false) {
  EngineOptions o;
  o.evaluator.worst_case = false;
  o.start_at_first_slot_velocity = !from_hover;
  return Engine(MakeWorld(s), o).Run(planner);
}

TEST(EngineTest, ConstantVelocityFlightCostsExactlyTheSlotModel) {
  const Scenario s = PaperScenario();
  EngineOptions o;
  o.evaluator.worst_case = false;
  const Engine engine(MakeWorld(s), o);
  StraightPlanner planner;
  const RunResult r = engine.Run(planner);
  ASSERT_TRUE(r.ok()) << r.error;
  // Straight line at one speed, entered at that speed: no acceleration, so
  // kappa = 1 and the integrated power is P(10 m/s) = 195.788 W all along
  // (derived by hand in tests/models/propulsion_test.cpp).
  const double planned = r.planned.totals.propulsion_energy_j;
  EXPECT_NEAR(planned, 40 * 195.78809162354878, 1e-9);
  EXPECT_NEAR(r.flown_eval.totals.propulsion_energy_j / planned, 1.0, 1e-6);
  EXPECT_LT(r.max_deviation_m, 1e-6);
  // Level flight at constant speed: the thrust is the weight, m g.
  EXPECT_NEAR(r.max_thrust_n, 2.0 * 9.80665, 1e-6);
  EXPECT_NEAR((r.flown.rows[40].q_m - s.mission.end_m).norm(), 0.0, 1e-6);
}

TEST(EngineTest, StartingFromHoverCostsMoreThanTheSlotModel) {
  const Scenario s = PaperScenario();
  StraightPlanner planner;
  const RunResult r = Fly(s, planner, /*from_hover=*/true);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_GT(r.max_deviation_m, 0.1);  // it lags the reference while speeding up
  EXPECT_GT(r.slots[0].propulsion_energy_j, r.planned.slots[0].propulsion_energy_j);
}

TEST(EngineTest, SharpTurnCostsMoreFlownEnergyThanPlanned) {
  const Scenario s = PaperScenario();
  ReplayPlanner planner(TurnPlan(s));
  const RunResult r = Fly(s, planner);
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_TRUE(r.planned.valid);
  // Slots away from the corner cost what the model says; around it the
  // UAV brakes and accelerates with more thrust than its weight.
  EXPECT_GT(r.flown_eval.totals.propulsion_energy_j, r.planned.totals.propulsion_energy_j + 1.0);
  EXPECT_NEAR(r.slots[10].propulsion_energy_j, r.planned.slots[10].propulsion_energy_j,
              1e-6 * r.planned.slots[10].propulsion_energy_j);
  EXPECT_GT(r.max_deviation_m, 0.5);
}

TEST(EngineTest, SmallerAccelerationLimitMeansLargerDeviationAndLessThrustEnergy) {
  // A weaker UAV cannot follow the corner: it strays further from the
  // commanded path, and it turns with less thrust, so the part of the
  // energy that the extra thrust costs (flown minus the same flight at
  // kappa = 1) shrinks. The total extra energy is not monotone (catch-up
  // speed costs too), so it is not asserted. Every a_max here still reaches
  // q_F, so all four fly the same mission.
  Scenario s = PaperScenario();
  double last_deviation = -1.0, last_thrust_share = std::numeric_limits<double>::infinity();
  for (double a_max : {50.0, 20.0, 5.0, 2.0}) {
    s.dynamics.max_accel_mps2 = a_max;
    ReplayPlanner planner(TurnPlan(s));
    const RunResult r = Fly(s, planner);
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_TRUE(r.reached_end);
    EXPECT_LT((r.flown.rows.back().q_m - s.mission.end_m).norm(), 0.1) << "a_max " << a_max;
    double thrust_share = 0.0;
    for (const FlownSlot& f : r.slots) thrust_share += f.propulsion_energy_j - f.propulsion_energy_level_j;
    EXPECT_GT(thrust_share, 0.0);
    EXPECT_GT(r.max_deviation_m, last_deviation) << "a_max " << a_max;
    EXPECT_LT(thrust_share, last_thrust_share) << "a_max " << a_max;
    last_deviation = r.max_deviation_m;
    last_thrust_share = thrust_share;
  }
}

TEST(EngineTest, AUavThatCannotFollowIsFlagged) {
  Scenario s = PaperScenario();
  s.dynamics.max_accel_mps2 = 0.5;
  ReplayPlanner planner(TurnPlan(s));
  const RunResult r = Fly(s, planner);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.reached_end);
}

TEST(EngineTest, ClosedFormVelocityResponseFromHover) {
  // k_p = 0 and an acceleration limit never reached: v' = k_d (v_ref - v)
  // from v(0) = 0, so v(t) = v_ref (1 - exp(-k_d t)) along x.
  Scenario s = PaperScenario();
  s.dynamics.position_gain_per_s2 = 0.0;
  s.dynamics.velocity_gain_per_s = 0.5;
  s.dynamics.max_accel_mps2 = 100.0;
  StraightPlanner planner;
  const RunResult r = Fly(s, planner, /*from_hover=*/true);
  ASSERT_TRUE(r.ok()) << r.error;
  for (int n : {1, 2, 5, 10}) {
    const double t = n * 1.0;
    // x(t) = x0 + v_ref (t - (1 - exp(-k t)) / k), v_ref = 10 m/s, k = 0.5 /s.
    EXPECT_NEAR(r.flown.rows[n].q_m.x(), -100.0 + 10.0 * (t - (1 - std::exp(-0.5 * t)) / 0.5), 1e-6) << n;
    EXPECT_NEAR(r.slots[n - 1].end_speed_mps, 10.0 * (1 - std::exp(-0.5 * t)), 1e-6) << n;
  }
}

TEST(EngineTest, OnlinePlannerSeesTheStateReached) {
  const Scenario s = PaperScenario();
  ReplayPlanner planner(TurnPlan(s));
  const RunResult r = Fly(s, planner);
  ASSERT_EQ(planner.seen.size(), 40u);
  for (int n = 1; n <= 40; ++n) {
    EXPECT_EQ(planner.seen[n - 1].slot, n);
    EXPECT_EQ(planner.seen[n - 1].q_m, r.flown.rows[n - 1].q_m);
  }
}

TEST(EngineTest, PlannerFaultsNameThePlannerAndSlotAndKeepEarlierSlots) {
  const Scenario s = PaperScenario();
  EngineOptions o;
  o.evaluator.worst_case = false;
  const Engine engine(MakeWorld(s), o);
  struct Case {
    ReplayPlanner::Fault fault;
    const char* expected;
    RunStatus status;
  };
  for (const Case& c :
       {Case{ReplayPlanner::Fault::kThrow, "planner 'replay', slot 7: boom", RunStatus::kPlannerFailed},
        Case{ReplayPlanner::Fault::kNan, "planner 'replay', slot 7: command has a NaN", RunStatus::kPlannerFailed},
        Case{ReplayPlanner::Fault::kTooFast, "planner 'replay', slot 7: infeasible command: row 7: speed",
             RunStatus::kInfeasibleCommand}}) {
    ReplayPlanner planner(DirectPathPlan(s), c.fault, 7);
    const RunResult r = engine.Run(planner);
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.status, c.status) << ToString(r.status);
    EXPECT_EQ(r.failed_slot, 7);
    EXPECT_EQ(r.completed_slots, 6);
    EXPECT_EQ(r.flown.rows.size(), 7u);  // rows 0..6 kept
    EXPECT_EQ(r.error.rfind(c.expected, 0), 0u) << r.error;
  }
}

}  // namespace
}  // namespace uavsec

namespace uavsec {
namespace {

// A planner's bug (a logic_error other than invalid_argument) is not the
// run's failure: it leaves the engine, and the command exits 1, instead of
// becoming a "planner failed" status that a Monte Carlo trial would count
// and move past.
TEST(EngineTest, APlannersBugLeavesTheEngine) {
  const Scenario s = PaperScenario();
  EngineOptions o;
  o.evaluator.worst_case = false;
  const Engine engine(MakeWorld(s), o);
  ReplayPlanner planner(DirectPathPlan(s), ReplayPlanner::Fault::kBug, 3);
  EXPECT_THROW(engine.Run(planner), std::logic_error);
  EXPECT_TRUE(IsBug(std::out_of_range("x")));
  EXPECT_FALSE(IsBug(std::invalid_argument("x")));
  EXPECT_FALSE(IsBug(std::runtime_error("x")));
}

}  // namespace
}  // namespace uavsec
