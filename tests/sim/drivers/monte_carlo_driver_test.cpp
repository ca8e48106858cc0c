#include "sim/drivers/monte_carlo_driver.hpp"

#include <unistd.h>  // getpid: the BLAS variants of a suite run concurrently

#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "planners/registry.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/scenario_yaml.hpp"

namespace uavsec {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class MonteCarloDriverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("uavsec_mc_driver_test." + std::to_string(::getpid()) + "." +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Two cheap planners (no solver), evaluate mode, `samples` uniform trials.
  MonteCarloJob Job(std::int64_t samples, const std::string& out, const std::string& checkpoint) const {
    MonteCarloJob job;
    job.world = &world_;
    job.scenario_source = "paper";
    job.description.scenario_fingerprint = ScenarioFingerprint(world_.scenario());
    job.description.mode = "evaluate";
    job.description.seed = 7;
    job.description.distribution = "uniform";
    job.description.planners = {"direct", "straight beam=eve"};
    job.planners = {{"direct", [] { return MakeBuiltInPlanner("direct"); }},
                    {"straight", [] { return MakeBuiltInPlanner("straight", {{"beam", "eve"}}); }}};
    job.options.samples = samples;
    job.options.seed = 7;
    job.options.threads = 2;
    job.out_dir = (dir_ / out).string();
    job.checkpoint = checkpoint.empty() ? "" : (dir_ / checkpoint).string();
    fs::create_directories(job.out_dir);
    return job;
  }

  const World world_ = MakeWorld(PaperScenario());
  fs::path dir_;
};

// A run killed after 25 trials and resumed to 60 writes the same files, to
// the byte, as one uninterrupted run of 60; the resumed trials are not rerun.
TEST_F(MonteCarloDriverTest, AResumedRunWritesTheSameFilesAsAnUninterruptedOne) {
  const MonteCarloOutcome first = RunMonteCarloJob(Job(25, "a", "run.ckpt"), {}, {}, {});
  EXPECT_EQ(first.resumed_trials, 0u);
  ASSERT_TRUE(fs::exists(dir_ / "run.ckpt"));
  std::int64_t run_after_resume = -1;
  const MonteCarloOutcome resumed =
      RunMonteCarloJob(Job(60, "a", "run.ckpt"), {}, {}, [&](std::int64_t done, std::int64_t total) {
        run_after_resume = total;
        (void)done;
      });
  EXPECT_EQ(resumed.resumed_trials, 25u);
  EXPECT_EQ(run_after_resume, 35);  // only the 35 new trials were run
  const MonteCarloOutcome whole = RunMonteCarloJob(Job(60, "b", ""), {}, {}, {});
  ASSERT_TRUE(resumed.wrote_outputs && whole.wrote_outputs);
  ASSERT_EQ(whole.stats.size(), 2u);
  EXPECT_EQ(whole.stats[0].trials, 60);
  for (const char* f : {"trials.csv", "montecarlo.json"}) {
    const std::string a = Slurp(dir_ / "a" / f), b = Slurp(dir_ / "b" / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, b) << f;
  }
  EXPECT_TRUE(fs::exists(dir_ / "a" / "run-info.json"));
}

// The CLI proves the output folder writable in before_trials: it runs once,
// after the checkpoint was read and before the first trial.
TEST_F(MonteCarloDriverTest, BeforeTrialsRunsOnceAfterTheCheckpointAndBeforeAnyTrial) {
  int calls = 0;
  bool trial_seen_first = false;
  RunMonteCarloJob(Job(10, "a", ""), {}, [&] { ++calls; },
                   [&](std::int64_t done, std::int64_t) { trial_seen_first |= (done > 0 && calls == 0); });
  EXPECT_EQ(calls, 1);
  EXPECT_FALSE(trial_seen_first);
  // A checkpoint of another run is bad input, reported before before_trials.
  RunMonteCarloJob(Job(10, "a", "run.ckpt"), {}, {}, {});
  MonteCarloJob other = Job(10, "a", "run.ckpt");
  other.description.seed = 8;
  other.options.seed = 8;
  calls = 0;
  EXPECT_THROW(RunMonteCarloJob(other, {}, [&] { ++calls; }, {}), InputError);
  EXPECT_EQ(calls, 0);
}

// Two ranks in one process, their blocks passed by hand: rank 1 writes
// nothing, rank 0 merges its own trials with rank 1's blocks and writes what
// one rank would; with checkpoints, a rerun of both resumes every trial.
TEST_F(MonteCarloDriverTest, RanksSplitTheTrialsAndRankZeroWritesThemAll) {
  for (const std::string ckpt : {"", "ranks.ckpt"}) {
    std::deque<std::vector<Trial>> blocks;
    std::size_t sent = 0;
    MonteCarloRanks r1{1, 2, [&](const std::vector<Trial>& block, int) {
                         blocks.push_back(block);
                         sent += block.size();
                       },
                       {}};
    const MonteCarloOutcome o1 = RunMonteCarloJob(Job(30, "r1", ckpt), r1, {}, {});
    EXPECT_FALSE(o1.wrote_outputs);
    EXPECT_EQ(sent, 15u);
    for (const auto& b : blocks) {
      for (const Trial& t : b) EXPECT_EQ(t.index % 2, 1);
    }
    MonteCarloRanks r0{0, 2, {}, [&](int from, int, bool wait) {
                         EXPECT_EQ(from, 1);
                         if (blocks.empty()) {
                           EXPECT_FALSE(wait) << "rank 0 waits for a block rank 1 never sent";
                           return std::vector<Trial>{};
                         }
                         std::vector<Trial> b = blocks.front();
                         blocks.pop_front();
                         return b;
                       }};
    const MonteCarloOutcome o0 = RunMonteCarloJob(Job(30, "r", ckpt), r0, {}, {});
    ASSERT_TRUE(o0.wrote_outputs);
    EXPECT_TRUE(blocks.empty());
    RunMonteCarloJob(Job(30, "one", ""), {}, {}, {});
    EXPECT_EQ(Slurp(dir_ / "r" / "trials.csv"), Slurp(dir_ / "one" / "trials.csv"));
    EXPECT_EQ(Slurp(dir_ / "r" / "montecarlo.json"), Slurp(dir_ / "one" / "montecarlo.json"));
    if (!ckpt.empty()) {
      EXPECT_TRUE(fs::exists(dir_ / (ckpt + ".rank0of2")) && fs::exists(dir_ / (ckpt + ".rank1of2")));
      blocks.clear();
      EXPECT_EQ(RunMonteCarloJob(Job(30, "r1", ckpt), r1, {}, {}).resumed_trials, 15u);
      EXPECT_EQ(RunMonteCarloJob(Job(30, "r2", ckpt), r0, {}, {}).resumed_trials, 15u);
      EXPECT_EQ(Slurp(dir_ / "r2" / "trials.csv"), Slurp(dir_ / "one" / "trials.csv"));
    }
  }
}

// Rank 0 runs ahead of a slow rank only so far: with blocks that "arrive"
// only when it waits, and room for 4 trials ahead, it must stop and wait
// for rank 1 in the middle of its own trials (not only at the end), and
// still writes what one rank would.
TEST_F(MonteCarloDriverTest, RankZeroWaitsForASlowRankOnceItIsFarAhead) {
  std::deque<std::vector<Trial>> blocks;
  MonteCarloRanks r1{1, 2, [&](const std::vector<Trial>& block, int) {
                       // Blocks of one trial, so the merge needs many.
                       for (const Trial& t : block) blocks.push_back({t});
                     },
                     {}};
  RunMonteCarloJob(Job(60, "r1", ""), r1, {}, {});
  ASSERT_EQ(blocks.size(), 30u);
  int waits_before_end = 0;
  std::int64_t own_done = 0;
  MonteCarloRanks r0{0, 2, {}, [&](int, int, bool wait) {
                       if (!wait) return std::vector<Trial>{};  // nothing has arrived
                       if (own_done < 30) ++waits_before_end;
                       EXPECT_FALSE(blocks.empty());
                       std::vector<Trial> b = blocks.front();
                       blocks.pop_front();
                       return b;
                     }};
  r0.max_ahead = 4;
  const MonteCarloOutcome o0 =
      RunMonteCarloJob(Job(60, "r", ""), r0, {}, [&](std::int64_t done, std::int64_t) { own_done = done; });
  ASSERT_TRUE(o0.wrote_outputs);
  EXPECT_GT(waits_before_end, 0) << "rank 0 never waited while it still had trials of its own to run";
  RunMonteCarloJob(Job(60, "one", ""), {}, {}, {});
  EXPECT_EQ(Slurp(dir_ / "r" / "trials.csv"), Slurp(dir_ / "one" / "trials.csv"));
  EXPECT_EQ(Slurp(dir_ / "r" / "montecarlo.json"), Slurp(dir_ / "one" / "montecarlo.json"));
}

// Fewer trials than ranks: rank 1 owns none, sends nothing, and rank 0
// writes the one trial.
TEST_F(MonteCarloDriverTest, FewerTrialsThanRanks) {
  bool sent = false;
  MonteCarloRanks r1{1, 2, [&](const std::vector<Trial>&, int) { sent = true; }, {}};
  RunMonteCarloJob(Job(1, "r1", ""), r1, {}, {});
  EXPECT_FALSE(sent);
  MonteCarloRanks r0{0, 2, {}, [&](int, int, bool wait) {
                       EXPECT_FALSE(wait) << "rank 0 waits for a rank that owns no trial";
                       return std::vector<Trial>{};
                     }};
  const MonteCarloOutcome o0 = RunMonteCarloJob(Job(1, "r", ""), r0, {}, {});
  ASSERT_TRUE(o0.wrote_outputs);
  RunMonteCarloJob(Job(1, "one", ""), {}, {}, {});
  EXPECT_EQ(Slurp(dir_ / "r" / "trials.csv"), Slurp(dir_ / "one" / "trials.csv"));
}

// A checkpoint holding more trials than a shorter rerun asks for: the rerun
// takes its first ones and leaves the file whole, so a longer run after it
// still resumes them all.
TEST_F(MonteCarloDriverTest, ACheckpointLongerThanTheRunIsKeptWhole) {
  RunMonteCarloJob(Job(40, "a", "long.ckpt"), {}, {}, {});
  const std::string before = Slurp(dir_ / "long.ckpt");
  const MonteCarloOutcome shorter = RunMonteCarloJob(Job(10, "b", "long.ckpt"), {}, {}, {});
  EXPECT_EQ(shorter.resumed_trials, 10u);
  EXPECT_EQ(Slurp(dir_ / "long.ckpt"), before);
  RunMonteCarloJob(Job(10, "c", ""), {}, {}, {});
  EXPECT_EQ(Slurp(dir_ / "b" / "montecarlo.json"), Slurp(dir_ / "c" / "montecarlo.json"));
  const MonteCarloOutcome longer = RunMonteCarloJob(Job(50, "d", "long.ckpt"), {}, {}, {});
  EXPECT_EQ(longer.resumed_trials, 40u);
  RunMonteCarloJob(Job(50, "e", ""), {}, {}, {});
  EXPECT_EQ(Slurp(dir_ / "d" / "trials.csv"), Slurp(dir_ / "e" / "trials.csv"));
}

// --trials none: no trials.csv, the same statistics (and the CDF a figure
// draws, in montecarlo.json) as with it.
TEST_F(MonteCarloDriverTest, WithoutTrialsCsvTheStatisticsAreTheSame) {
  RunMonteCarloJob(Job(40, "with", ""), {}, {}, {});
  MonteCarloJob job = Job(40, "without", "");
  job.write_trials_csv = false;
  RunMonteCarloJob(job, {}, {}, {});
  EXPECT_FALSE(fs::exists(dir_ / "without" / "trials.csv"));
  const std::string json = Slurp(dir_ / "without" / "montecarlo.json");
  EXPECT_EQ(json, Slurp(dir_ / "with" / "montecarlo.json"));
  EXPECT_NE(json.find("\"see_cdf\""), std::string::npos);
}

// A checkpoint whose trials have a gap in this rank's share (a format-1 file
// rewritten from unordered batches) is refused, naming the line.
TEST_F(MonteCarloDriverTest, ACheckpointWithAGapIsRefused) {
  RunMonteCarloJob(Job(6, "a", "gap.ckpt"), {}, {}, {});
  std::string text = Slurp(dir_ / "gap.ckpt");
  const std::size_t line8 = text.find('\n', text.find("\n1 ") + 1);  // end of trial 1's line
  const std::size_t line9 = text.find('\n', line8 + 1);
  text.erase(line8 + 1, line9 - line8);  // trial 2 removed
  std::ofstream(dir_ / "gap.ckpt") << text;
  try {
    RunMonteCarloJob(Job(6, "a", "gap.ckpt"), {}, {}, {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 9 holds trial 3 where trial 2 belongs"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uavsec
