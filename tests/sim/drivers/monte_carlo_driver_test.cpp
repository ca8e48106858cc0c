#include "sim/drivers/monte_carlo_driver.hpp"

#include <unistd.h>  // getpid: the BLAS variants of a suite run concurrently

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

// Two ranks in one process, gathered by hand: rank 1 writes nothing, rank 0
// writes what one rank would.
TEST_F(MonteCarloDriverTest, RanksSplitTheTrialsAndRankZeroWritesThemAll) {
  std::vector<Trial> from_rank1;
  MonteCarloRanks r1{1, 2, [&](const std::vector<Trial>& mine, int) {
                       from_rank1 = mine;
                       return std::vector<Trial>{};
                     }};
  const MonteCarloOutcome o1 = RunMonteCarloJob(Job(30, "r", ""), r1, {}, {});
  EXPECT_FALSE(o1.wrote_outputs);
  EXPECT_EQ(from_rank1.size(), 15u);
  for (const Trial& t : from_rank1) EXPECT_EQ(t.index % 2, 1);
  MonteCarloRanks r0{0, 2, [&](const std::vector<Trial>& mine, int) {
                       std::vector<Trial> all = mine;
                       all.insert(all.end(), from_rank1.begin(), from_rank1.end());
                       return all;
                     }};
  const MonteCarloOutcome o0 = RunMonteCarloJob(Job(30, "r", ""), r0, {}, {});
  ASSERT_TRUE(o0.wrote_outputs);
  RunMonteCarloJob(Job(30, "one", ""), {}, {}, {});
  EXPECT_EQ(Slurp(dir_ / "r" / "trials.csv"), Slurp(dir_ / "one" / "trials.csv"));
  EXPECT_EQ(Slurp(dir_ / "r" / "montecarlo.json"), Slurp(dir_ / "one" / "montecarlo.json"));
}

}  // namespace
}  // namespace uavsec
