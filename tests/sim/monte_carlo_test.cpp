#include "sim/monte_carlo.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

#include <gtest/gtest.h>
#include <unistd.h>  // getpid: the BLAS variants of a suite run concurrently

#include "models/plan.hpp"
#include "models/see_bound.hpp"
#include "models/slot_scorer.hpp"
#include "planners/direct_path.hpp"
#include "planners/registry.hpp"
#include "sim/eve_sampler.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/monte_carlo_output.hpp"

namespace uavsec {
namespace {

std::vector<MonteCarloPlanner> Planners(const std::vector<std::pair<std::string, PlannerOptions>>& list) {
  std::vector<MonteCarloPlanner> out;
  for (const auto& [name, options] : list) {
    out.push_back({name, [name = name, options = options] { return MakeBuiltInPlanner(name, options); }});
  }
  return out;
}

bool SameTrials(const std::vector<Trial>& a, const std::vector<Trial>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].index != b[i].index || a[i].eve_m != b[i].eve_m || a[i].scores.size() != b[i].scores.size()) return false;
    for (std::size_t k = 0; k < a[i].scores.size(); ++k) {
      const TrialScore &x = a[i].scores[k], &y = b[i].scores[k];
      if (x.ok != y.ok || x.see_bit_per_hz_per_j != y.see_bit_per_hz_per_j ||
          x.secrecy_bit_per_hz != y.secrecy_bit_per_hz || x.outage_slots != y.outage_slots) {
        return false;
      }
    }
  }
  return true;
}

TEST(MonteCarloTest, WithAPointDiskEveryTrialIsTheDeterministicEvaluation) {
  // eps = 0: every draw is the nominal eve, where the bound is the true rate
  // (SlotScorerTest.BoundEqualsPointRateWhenTheDiskIsAPoint), so each trial's
  // SEE is the plan's SEE by the bound, to round-off.
  Scenario s = PaperScenario();
  s.eve.radius_m = 0.0;
  MonteCarloOptions o;
  o.samples = 50;
  std::vector<double> bound;
  const auto trials = RunTrials(MakeWorld(s), Planners({{"straight", {{"beam", "eve"}}}}), o, {}, {}, {}, {}, &bound);
  ASSERT_EQ(trials.size(), 50u);
  for (const Trial& t : trials) {
    EXPECT_EQ(t.eve_m, s.eve.nominal_position_m.head<2>());
    EXPECT_NEAR(t.scores[0].see_bit_per_hz_per_j, bound[0], 1e-15) << t.index;
  }
  const auto stats = Summarize({"straight"}, trials, s.mission.num_slots);
  EXPECT_NEAR(stats[0].mean_see, bound[0], 1e-15);
  EXPECT_NEAR(stats[0].sd_see, 0.0, 1e-15);
}

TEST(MonteCarloTest, ResultsAreIdenticalForOneAndTwoThreadsAndForASplitRun) {
  const Scenario s = PaperScenario();
  const auto planners = Planners({{"straight", {{"beam", "eve"}}}, {"straight", {}}});
  MonteCarloOptions o;
  o.samples = 3000;
  o.threads = 1;
  const auto one = RunTrials(MakeWorld(s), planners, o, {}, {}, {}, {}, nullptr);
  o.threads = 2;
  const auto two = RunTrials(MakeWorld(s), planners, o, {}, {}, {}, {}, nullptr);
  EXPECT_TRUE(SameTrials(one, two));
  // Two "ranks" (odd and even trials) merged: the same trials.
  auto even = RunTrials(MakeWorld(s), planners, o, {}, [](std::int64_t i) { return i % 2 == 0; }, {}, {}, nullptr);
  const auto odd = RunTrials(MakeWorld(s), planners, o, {}, [](std::int64_t i) { return i % 2 == 1; }, {}, {}, nullptr);
  even.insert(even.end(), odd.begin(), odd.end());
  std::sort(even.begin(), even.end(), [](const Trial& a, const Trial& b) { return a.index < b.index; });
  EXPECT_TRUE(SameTrials(one, even));
  // Skipped trials (a checkpoint's) are not run again.
  const auto rest = RunTrials(MakeWorld(s), planners, o, {0, 1, 2}, {}, {}, {}, nullptr);
  ASSERT_EQ(rest.size(), 2997u);
  EXPECT_EQ(rest.front().index, 3);
  // Without jamming nothing depends on the slot: a trial is in outage in
  // every slot or in none, exactly where the unjammed eve out-hears the user
  // (counted here independently from the scorer's rates).
  const auto stats = Summarize({"eve", "zero"}, one, s.mission.num_slots);
  const SlotScorer scorer(MakeWorld(s));
  const SlotState quiet = scorer.PrepareSlot(s.mission.start_m, Eigen::Vector3d::Zero(), Eigen::VectorXcd::Zero(16));
  const double r_u = scorer.UserRate_bps_per_hz(quiet);
  int out_heard = 0;
  for (const Trial& t : one) out_heard += scorer.EveRate_bps_per_hz(quiet, t.eve_m.x(), t.eve_m.y()) >= r_u ? 1 : 0;
  EXPECT_GT(out_heard, 0);
  EXPECT_DOUBLE_EQ(stats[1].outage_mission_probability, out_heard / 3000.0);
  EXPECT_DOUBLE_EQ(stats[1].outage_slot_probability, stats[1].outage_mission_probability);
  EXPECT_LT(stats[0].outage_mission_probability, 1.0);
  EXPECT_LE(stats[0].p5_see, stats[0].p50_see);
  EXPECT_LE(stats[0].p50_see, stats[0].p95_see);
  EXPECT_LE(stats[0].ci95_low_see, stats[0].mean_see);
  EXPECT_GE(stats[0].mean_see, stats[0].worst_see);
}

TEST(MonteCarloTest, CheckpointRoundTripsExactlyAndRefusesAnotherRun) {
  const Scenario s = PaperScenario();
  MonteCarloOptions o;
  o.samples = 20;
  const auto trials = RunTrials(MakeWorld(s), Planners({{"straight", {{"beam", "eve"}}}}), o, {}, {}, {}, {}, nullptr);
  MonteCarloDescription d{"fedcba9876543210", "evaluate", 1, "uniform", {"straight beam=eve"}};
  const auto path = (std::filesystem::temp_directory_path() / ("uavsec_mc_checkpoint_test." + std::to_string(::getpid()))).string();
  std::filesystem::remove(path);
  EXPECT_TRUE(ReadCheckpoint(path, d).empty());
  WriteCheckpoint(path, d, trials);
  EXPECT_TRUE(SameTrials(ReadCheckpoint(path, d), trials));
  MonteCarloDescription other = d;
  other.seed = 2;
  try {
    ReadCheckpoint(path, other);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another seed (1, now 2)"), std::string::npos) << e.what();
  }
  other = d;
  other.scenario_fingerprint = "0123456789abcdef";
  EXPECT_THROW(ReadCheckpoint(path, other), InputError);
  std::filesystem::remove(path);
}

TEST(MonteCarloTest, SummaryConfidenceIntervalHoldsAClosedFormMean) {
  // Trials whose "SEE" is r^2 of a uniform draw over the disk: the closed
  // form E[r^2] = eps^2 / 2 must lie in Summarize's own 95% interval, and
  // the percentiles of r^2 / eps^2 ~ U(0, 1) must be near 0.05, 0.5, 0.95.
  const Scenario s = PaperScenario();
  const EveSampler sampler(s, {}, 11);
  const Eigen::Vector2d c = s.eve.nominal_position_m.head<2>();
  const double eps2 = s.eve.radius_m * s.eve.radius_m;
  std::vector<Trial> trials;
  for (int i = 0; i < 20000; ++i) {
    Trial t;
    t.index = i;
    t.eve_m = sampler.TruePosition(i);
    const double r2 = (t.eve_m - c).squaredNorm();
    t.scores.push_back({true, r2, r2, 0});
    trials.push_back(t);
  }
  const PlannerStatistics st = Summarize({"r2"}, trials, 40)[0];
  EXPECT_LE(st.ci95_low_see, eps2 / 2);
  EXPECT_GE(st.ci95_high_see, eps2 / 2);
  EXPECT_LT(st.ci95_high_see - st.ci95_low_see, 0.02 * eps2);  // 20000 draws: a narrow interval
  EXPECT_NEAR(st.p5_see / eps2, 0.05, 0.01);
  EXPECT_NEAR(st.p50_see / eps2, 0.50, 0.01);
  EXPECT_NEAR(st.p95_see / eps2, 0.95, 0.01);
  EXPECT_EQ(st.outage_mission_probability, 0.0);
  // A planner that failed everywhere has no statistics, not zeros.
  for (Trial& t : trials) t.scores[0].ok = false;
  const PlannerStatistics none = Summarize({"r2"}, trials, 40)[0];
  EXPECT_EQ(none.trials, 0);
  EXPECT_EQ(none.failed_trials, 20000);
  EXPECT_TRUE(std::isnan(none.mean_see));
}

TEST(MonteCarloTest, ReplanWithAPointDiskIsTheDeterministicPlanEveryTrialOnAnyThreadCount) {
  // Replan mode, eps = 0: the estimate is the truth is the nominal eve, so
  // every trial's plan is the one deterministic plan, scored where the bound
  // is exact. fixed-antenna runs IPOPT and CSDP: 1 and 2 threads must agree.
  Scenario s = PaperScenario();
  s.eve.radius_m = 0.0;
  s.mission.num_slots = 10;
  MonteCarloOptions o;
  o.mode = MonteCarloOptions::Mode::kReplan;
  o.samples = 4;
  o.threads = 1;
  const auto planners = Planners({{"fixed-antenna", {{"max_iterations", "1"}}}});
  const auto one = RunTrials(MakeWorld(s), planners, o, {}, {}, {}, {}, nullptr);
  o.threads = 2;
  const auto two = RunTrials(MakeWorld(s), planners, o, {}, {}, {}, {}, nullptr);
  EXPECT_TRUE(SameTrials(one, two));
  MonteCarloOptions evaluate;
  evaluate.samples = 1;
  std::vector<double> bound;
  RunTrials(MakeWorld(s), planners, evaluate, {}, {}, {}, {}, &bound);
  for (const Trial& t : one) {
    ASSERT_TRUE(t.scores[0].ok);
    EXPECT_NEAR(t.scores[0].see_bit_per_hz_per_j, bound[0], 1e-15) << t.index;
  }
}

TEST(MonteCarloTest, DamagedCheckpointIsRefused) {
  MonteCarloDescription d{"s", "evaluate", 1, "uniform", {"straight"}};
  const auto path = (std::filesystem::temp_directory_path() / ("uavsec_mc_damaged." + std::to_string(::getpid()))).string();
  Trial t;
  t.index = 3;
  t.scores.push_back({true, 0.5, 1.0, 2});
  WriteCheckpoint(path, d, {t, t});  // trial 3 twice
  EXPECT_THROW(ReadCheckpoint(path, d), InputError);
  WriteCheckpoint(path, d, {t});
  {
    std::ofstream out(path, std::ios::app);
    out << "4 0x0p+0 0x0p+0 nan nan 1 0x1p-1 zero 2\n";  // a word where a number belongs
  }
  try {
    ReadCheckpoint(path, d);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 8 has 'zero' where a number belongs"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

// Only a failed plan becomes "planner 'x' failed to plan" (exit 1): bad
// input from a planner's factory stays bad input (exit 2) and a bug stays
// a bug (a logic_error, exit 1 as an internal error), whatever the layer.
TEST(MonteCarloTest, EvaluateModeKeepsTheTypeOfWhatAPlannerThrows) {
  const World world = MakeWorld(PaperScenario());
  MonteCarloOptions o;
  o.samples = 2;
  const std::vector<MonteCarloPlanner> bad_input = {
      {"p", []() -> std::unique_ptr<Planner> { throw InputError("plugin option 'x' is unknown"); }}};
  EXPECT_THROW(RunTrials(world, bad_input, o, {}, {}, {}, {}, nullptr), InputError);
  const std::vector<MonteCarloPlanner> bug = {
      {"p", []() -> std::unique_ptr<Planner> { throw std::out_of_range("index 9 of 3"); }}};
  EXPECT_THROW(RunTrials(world, bug, o, {}, {}, {}, {}, nullptr), std::out_of_range);
  // A planner that fails (its command throws a runtime_error) is named.
  class Failing final : public Planner {
   public:
    Failing() : Planner("failing") {}

   private:
    void DoStart(const World&) override {}
    SlotCommand DoCommand(const Observation&) override { throw std::runtime_error("boom"); }
  };
  const std::vector<MonteCarloPlanner> failing = {{"p", [] { return std::make_unique<Failing>(); }}};
  try {
    (void)RunTrials(world, failing, o, {}, {}, {}, {}, nullptr);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("planner 'p' failed to plan: ", 0), 0u) << e.what();
  }
}

TEST(MonteCarloTest, OptionsAreValidated) {
  MonteCarloOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.samples = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace uavsec

namespace uavsec {
namespace {

TEST(MonteCarloTest, HonoursBlockageOfTheBsEveLinks) {
  // A 30 m wall between the BS and the whole eve disk (directions 13 to 55
  // degrees at 55 - 65 m from the BS, the disk spanning 17.6 to 49.8), 10 m
  // beside the straight path. Without jamming (direct path, w = 0) the eve
  // hears the BS 20 dB weaker everywhere in the disk, so every trial's
  // secrecy is sum_n max(0, r_u - log2(1 + 0.01 S(p) / sigma_e^2)) dt, by
  // hand from the open-ground signal S(p) (over open ground: without the 0.01).
  Scenario city = PaperScenario();
  city.environment.boxes.push_back({{55.0, 10.0}, {65.0, 80.0}, 30.0});
  const World city_world = MakeWorld(city);
  const Plan plan = DirectPathPlan(city);
  ASSERT_TRUE(FindPlanViolations(city_world, plan).empty());
  const PointScorer mc_city(city_world, plan), mc_open(MakeWorld(PaperScenario()), plan);
  const SlotScorer open(MakeWorld(PaperScenario())), scorer(city_world);
  const Eigen::Vector3d q_B = city.base_station.position_m;
  const EveSampler sampler(city, EveDistribution{}, 1);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector2d p = sampler.TruePosition(i);
    ASSERT_TRUE(scorer.environment()->Blocked(q_B, {p.x(), p.y(), 0.0})) << p.transpose();
    const double snr = open.EveSignal_w(p.x(), p.y()) / open.noise_eve_w();
    const double r_e_city = std::log2(1.0 + 0.01 * snr), r_e_open = std::log2(1.0 + snr);
    double secrecy_city = 0.0, secrecy_open = 0.0;
    for (int n = 1; n <= plan.num_slots(); ++n) {
      const SlotState slot = scorer.PrepareSlot(plan.rows[n].q_m, plan.rows[n].phi_rad, plan.rows[n].w);
      const double r_u = scorer.UserRate_bps_per_hz(slot);  // the wall is off the BS -> user line
      secrecy_city += std::max(0.0, r_u - r_e_city) * city.dt_s();
      secrecy_open += std::max(0.0, r_u - r_e_open) * city.dt_s();
    }
    EXPECT_NEAR(mc_city.Score(p).secrecy_bit_per_hz, secrecy_city, 1e-9 * secrecy_city);
    EXPECT_NEAR(mc_open.Score(p).secrecy_bit_per_hz, secrecy_open, 1e-9 * (1.0 + secrecy_open));
    // 20 dB off the eve's SNR is worth ~6.6 bit/s/Hz in every one of 40 slots.
    EXPECT_GT(secrecy_city, secrecy_open + 200.0);
  }
}

}  // namespace
}  // namespace uavsec
