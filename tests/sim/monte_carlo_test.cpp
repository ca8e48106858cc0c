#include "sim/monte_carlo.hpp"

#include <filesystem>

#include <gtest/gtest.h>

#include "models/see_bound.hpp"
#include "models/slot_scorer.hpp"
#include "planners/registry.hpp"
#include "sim/input_error.hpp"
#include "sim/monte_carlo_output.hpp"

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
  const auto trials = RunTrials(s, Planners({{"straight", {{"beam", "eve"}}}}), o, {}, {}, {}, {}, &bound);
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
  const auto one = RunTrials(s, planners, o, {}, {}, {}, {}, nullptr);
  o.threads = 2;
  const auto two = RunTrials(s, planners, o, {}, {}, {}, {}, nullptr);
  EXPECT_TRUE(SameTrials(one, two));
  // Two "ranks" (odd and even trials) merged: the same trials.
  auto even = RunTrials(s, planners, o, {}, [](std::int64_t i) { return i % 2 == 0; }, {}, {}, nullptr);
  const auto odd = RunTrials(s, planners, o, {}, [](std::int64_t i) { return i % 2 == 1; }, {}, {}, nullptr);
  even.insert(even.end(), odd.begin(), odd.end());
  std::sort(even.begin(), even.end(), [](const Trial& a, const Trial& b) { return a.index < b.index; });
  EXPECT_TRUE(SameTrials(one, even));
  // Skipped trials (a checkpoint's) are not run again.
  const auto rest = RunTrials(s, planners, o, {0, 1, 2}, {}, {}, {}, nullptr);
  ASSERT_EQ(rest.size(), 2997u);
  EXPECT_EQ(rest.front().index, 3);
  // Without jamming nothing depends on the slot: a trial is in outage in
  // every slot or in none, exactly where the unjammed eve out-hears the user
  // (counted here independently from the scorer's rates).
  const auto stats = Summarize({"eve", "zero"}, one, s.mission.num_slots);
  const SlotScorer scorer(s);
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
  const auto trials = RunTrials(s, Planners({{"straight", {{"beam", "eve"}}}}), o, {}, {}, {}, {}, nullptr);
  MonteCarloDescription d{"scenario text", "evaluate", 1, "uniform", {"straight beam=eve"}};
  const auto path = (std::filesystem::temp_directory_path() / "uavsec_mc_checkpoint_test").string();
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
  other.scenario_yaml = "changed";
  EXPECT_THROW(ReadCheckpoint(path, other), InputError);
  std::filesystem::remove(path);
}

TEST(MonteCarloTest, OptionsAreValidated) {
  MonteCarloOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.samples = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace uavsec
