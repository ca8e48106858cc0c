#include "sim/monte_carlo.hpp"
#include "sim/monte_carlo_summary.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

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
#include "sim/io/plan_csv.hpp"
#include "sim/io/scenario_yaml.hpp"

namespace uavsec {
namespace {

std::vector<MonteCarloPlanner> Planners(const std::vector<std::pair<std::string, PlannerOptions>>& list) {
  std::vector<MonteCarloPlanner> out;
  for (const auto& [name, options] : list) {
    out.push_back({name, [name = name, options = options] { return MakeBuiltInPlanner(name, options); }});
  }
  return out;
}

std::vector<Trial> Read(const std::string& path, const MonteCarloDescription& d) {
  std::vector<Trial> out;
  ReadCheckpoint(path, d, [&](Trial&& t) { out.push_back(std::move(t)); });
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
  const auto trials = CollectTrials(MakeWorld(s), Planners({{"straight", {{"beam", "eve"}}}}), o, &bound);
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
  const auto one = CollectTrials(MakeWorld(s), planners, o);
  o.threads = 2;
  const auto two = CollectTrials(MakeWorld(s), planners, o);
  EXPECT_TRUE(SameTrials(one, two));
  // Two "ranks" (odd and even trials) merged: the same trials.
  const TrialRange evens = TrialRange::Share(3000, 0, 2), odds = TrialRange::Share(3000, 1, 2);
  auto even = CollectTrials(MakeWorld(s), planners, o, nullptr, &evens);
  const auto odd = CollectTrials(MakeWorld(s), planners, o, nullptr, &odds);
  even.insert(even.end(), odd.begin(), odd.end());
  std::sort(even.begin(), even.end(), [](const Trial& a, const Trial& b) { return a.index < b.index; });
  EXPECT_TRUE(SameTrials(one, even));
  // The trials a checkpoint holds (a prefix of the share) are not run again.
  const TrialRange after3 = TrialRange::Share(3000, 0, 1, 3);
  const auto rest = CollectTrials(MakeWorld(s), planners, o, nullptr, &after3);
  ASSERT_EQ(rest.size(), 2997u);
  EXPECT_EQ(rest.front().index, 3);
  EXPECT_EQ(rest.back().index, 2999);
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
  const auto trials = CollectTrials(MakeWorld(s), Planners({{"straight", {{"beam", "eve"}}}}), o);
  MonteCarloDescription d{"fedcba9876543210", "evaluate", 1, "uniform", {"straight beam=eve"}};
  const auto path = (std::filesystem::temp_directory_path() / ("uavsec_mc_checkpoint_test." + std::to_string(::getpid()))).string();
  std::filesystem::remove(path);
  EXPECT_EQ(Read(path, d).size(), 0u);
  {
    // Appended in two flushes: the file appears at the first (header and
    // trials together), the second appends.
    CheckpointWriter w(path, d, 0);
    for (int i = 0; i < 12; ++i) w.Append(trials[i]);
    EXPECT_FALSE(std::filesystem::exists(path));
    w.Flush();
    EXPECT_EQ(Read(path, d).size(), 12u);
    for (int i = 12; i < 20; ++i) w.Append(trials[i]);
    w.Flush();
  }
  EXPECT_TRUE(SameTrials(Read(path, d), trials));
  MonteCarloDescription other = d;
  other.seed = 2;
  try {
    Read(path, other);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("another seed (1, now 2)"), std::string::npos) << e.what();
  }
  other = d;
  other.scenario_fingerprint = "0123456789abcdef";
  EXPECT_THROW(Read(path, other), InputError);
  std::filesystem::remove(path);
}

// A kill in the middle of a write leaves a torn last line: the reader
// ignores it and a writer continuing the file cuts it off first.
TEST(MonteCarloTest, ATornLastCheckpointLineIsIgnoredAndCutOff) {
  MonteCarloDescription d{"s", "evaluate", 1, "uniform", {"straight"}};
  const auto path = (std::filesystem::temp_directory_path() / ("uavsec_mc_torn." + std::to_string(::getpid()))).string();
  std::vector<Trial> trials(3);
  for (int i = 0; i < 3; ++i) {
    trials[i].index = i;
    trials[i].scores.push_back({true, 0.25 * i, 1.0 + i, i});
  }
  const std::string whole = CheckpointText(d, trials);
  const std::string two = CheckpointText(d, {trials[0], trials[1]});
  for (std::size_t cut = two.size(); cut < whole.size(); ++cut) {
    std::ofstream(path, std::ios::binary) << whole.substr(0, cut);
    std::vector<Trial> got;
    const CheckpointContents c = ReadCheckpoint(path, d, [&](Trial&& t) { got.push_back(std::move(t)); });
    ASSERT_EQ(c.trials, 2) << cut;
    EXPECT_EQ(c.valid_bytes, two.size());
    EXPECT_EQ(c.torn_tail, cut > two.size());
    EXPECT_TRUE(SameTrials(got, {trials[0], trials[1]}));
    {
      CheckpointWriter w(path, d, c.valid_bytes);
      w.Append(trials[2]);
      w.Flush();
    }
    std::ifstream in(path, std::ios::binary);
    const std::string now((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(now, whole) << cut;
  }
  std::filesystem::remove(path);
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
  const auto one = CollectTrials(MakeWorld(s), planners, o);
  o.threads = 2;
  const auto two = CollectTrials(MakeWorld(s), planners, o);
  EXPECT_TRUE(SameTrials(one, two));
  MonteCarloOptions evaluate;
  evaluate.samples = 1;
  std::vector<double> bound;
  CollectTrials(MakeWorld(s), planners, evaluate, &bound);
  for (const Trial& t : one) {
    ASSERT_TRUE(t.scores[0].ok);
    EXPECT_NEAR(t.scores[0].see_bit_per_hz_per_j, bound[0], 1e-15) << t.index;
  }
}

// replan mode on two cores runs trials in forked worker processes: what a
// planner throws there leaves RunTrials with its own type (the failing
// trial is run again in this process), and a planner's failure is recorded.
TEST(MonteCarloTest, ReplanInWorkerProcessesKeepsTheTypeOfWhatAPlannerThrows) {
  Scenario s = PaperScenario();
  s.mission.num_slots = 6;
  const World world = MakeWorld(s);
  MonteCarloOptions o;
  o.mode = MonteCarloOptions::Mode::kReplan;
  o.samples = 6;
  o.threads = 2;
  const std::vector<MonteCarloPlanner> bad_input = {
      {"p", []() -> std::unique_ptr<Planner> { throw InputError("plugin option 'x' is unknown"); }}};
  try {
    CollectTrials(world, bad_input, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("plugin option 'x' is unknown"), std::string::npos) << e.what();
  }
  const std::vector<MonteCarloPlanner> bug = {
      {"p", []() -> std::unique_ptr<Planner> { throw std::out_of_range("index 9 of 3"); }}};
  EXPECT_THROW(CollectTrials(world, bug, o), std::out_of_range);
  const auto mixed = Planners({{"straight", {{"beam", "eve"}}}, {"straight", {}}});
  const auto two = CollectTrials(world, mixed, o);
  o.threads = 1;
  EXPECT_TRUE(SameTrials(two, CollectTrials(world, mixed, o)));
  ASSERT_EQ(two.size(), 6u);
  for (std::size_t i = 0; i < two.size(); ++i) EXPECT_EQ(two[i].index, static_cast<std::int64_t>(i));
}

// A sink that throws (a full disk under the checkpoint or trials.csv) ends
// the run with its error, on worker threads and in worker processes, with
// nothing left waiting.
TEST(MonteCarloTest, ASinkThatThrowsEndsTheRun) {
  Scenario s = PaperScenario();
  s.mission.num_slots = 6;
  const World world = MakeWorld(s);
  for (const auto mode : {MonteCarloOptions::Mode::kEvaluate, MonteCarloOptions::Mode::kReplan}) {
    MonteCarloOptions o;
    o.mode = mode;
    o.samples = mode == MonteCarloOptions::Mode::kEvaluate ? 20000 : 40;
    o.threads = 2;
    std::int64_t seen = 0;
    try {
      RunTrials(world, Planners({{"straight", {{"beam", "eve"}}}}), o, TrialRange::Share(o.samples),
                [&](Trial&& t) {
                  EXPECT_EQ(t.index, seen);
                  if (++seen == 7) throw std::runtime_error("disk full");
                },
                {}, nullptr);
      FAIL() << "the sink's error was lost";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "disk full");
    }
    EXPECT_EQ(seen, 7);
  }
}

TEST(MonteCarloTest, DamagedCheckpointIsRefused) {
  MonteCarloDescription d{"s", "evaluate", 1, "uniform", {"straight"}};
  const auto path = (std::filesystem::temp_directory_path() / ("uavsec_mc_damaged." + std::to_string(::getpid()))).string();
  Trial t;
  t.index = 3;
  t.scores.push_back({true, 0.5, 1.0, 2});
  std::ofstream(path) << CheckpointText(d, {t, t});  // trial 3 twice
  EXPECT_THROW(Read(path, d), InputError);
  std::ofstream(path) << CheckpointText(d, {t});
  {
    std::ofstream out(path, std::ios::app);
    out << "4 0x0p+0 0x0p+0 nan nan 1 0x1p-1 zero 2\n";  // a word where a number belongs
  }
  try {
    Read(path, d);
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
  EXPECT_THROW(CollectTrials(world, bad_input, o), InputError);
  const std::vector<MonteCarloPlanner> bug = {
      {"p", []() -> std::unique_ptr<Planner> { throw std::out_of_range("index 9 of 3"); }}};
  EXPECT_THROW(CollectTrials(world, bug, o), std::out_of_range);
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
    (void)CollectTrials(world, failing, o);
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

namespace uavsec {
namespace {

// The link maps (models/link_factor_map.hpp) change how fast a trial is
// scored, never its score: in urban.yaml's city, each committed urban plan
// scored at 4000 points (the disk, and beyond it where the maps end) with
// and without them, bit for bit.
TEST(MonteCarloTest, LinkMapsGiveTheSameScoresAsTheRays) {
  const std::string dir = std::string(UAVSEC_SOURCE_DIR);
  const World world = MakeWorld(LoadScenarioFile(dir + "/scenarios/urban.yaml"));
  const Scenario& s = world.scenario();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  std::vector<Eigen::Vector2d> points;
  while (points.size() < 4000) {
    const Eigen::Vector2d d(u(rng), u(rng));
    if (d.norm() <= 1.2) points.push_back(s.eve.nominal_position_m.head<2>() + s.eve.radius_m * d);
  }
  for (const char* name : {"proposed", "eve-oriented", "direct", "fixed-antenna"}) {
    const Plan plan = ReadPlanCsv(dir + "/docs/figures/urban_plans/" + name + ".csv");
    const PointScorer with(world, plan), without(world, plan, false);
    std::vector<TrialScore> a(points.size()), b(points.size());
    with.ScoreBatch(points.data(), points.size(), a.data());
    without.ScoreBatch(points.data(), points.size(), b.data());
    int outage = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      ASSERT_EQ(a[i].secrecy_bit_per_hz, b[i].secrecy_bit_per_hz) << name << " at " << points[i].transpose();
      ASSERT_EQ(a[i].outage_slots, b[i].outage_slots);
      outage += a[i].outage_slots;
    }
    EXPECT_GT(outage, 0) << name;  // not a disk where nothing happens
  }
}

}  // namespace
}  // namespace uavsec
