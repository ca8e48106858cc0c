#include "sim/drivers/sweep.hpp"

#include <unistd.h>  // getpid: the BLAS variants of a suite run concurrently

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "planners/registry.hpp"
#include "sim/drivers/compare.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/sweep_output.hpp"
#include "tests/sim/io/io_test_helpers.hpp"

namespace uavsec {
namespace {

std::string ErrorOf(const std::function<void()>& f) { return testing::InputErrorOf(f); }

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Each point's rows are compare's at that point; a checkpointed run
// resumed from a torn checkpoint gives the same bytes; another sweep's
// checkpoint is refused.
TEST(SweepTest, RowsAreCompareRowsAndResumeGivesTheSameBytes) {
  Scenario base = PaperScenario();
  base.mission.num_slots = 10;
  const std::vector<SweepAxis> axes = {ParseSweepAxis("jammer.power_w=2,8,20")};
  const std::vector<SweepPoint> points = BuildSweepPoints(base, axes);
  const std::vector<SweepPlanner> planners = {
      {"straight", {{"beam", "eve"}}, "", [](const World&) { return MakeBuiltInPlanner("straight", {{"beam", "eve"}}); }},
      {"direct", {{"max_iterations", "1"}}, "", [](const World&) { return MakeBuiltInPlanner("direct", {{"max_iterations", "1"}}); }}};
  const std::vector<World> worlds = BuildSweepWorlds(points, planners);
  SweepOptions o;
  o.threads = 1;
  o.mc_samples = 100;
  const std::string d = SweepDescription(base, axes, planners, o);
  const SweepResults whole = RunSweep(points, worlds, planners, o, d, "small", {}, {}, {});
  ASSERT_EQ(whole.points.size(), 3u);
  const std::string csv = SweepCsv(axes, whole.points);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3 * 2);

  // Point 1 by compare itself: its rows, less the two timing cells, are sweep.csv's.
  std::vector<CompareEntry> entries;
  for (const SweepPlanner& p : planners) entries.push_back({p.make(worlds[1]), p.options, ""});
  const Comparison c = RunComparison(worlds[1], entries, o.engine);
  std::istringstream compare_rows(ComparisonCsv(c)), sweep_rows(csv);
  std::string cline, sline;
  std::getline(compare_rows, cline);
  for (int i = 0; i < 3; ++i) std::getline(sweep_rows, sline);  // header, point 0's two rows
  for (int r = 0; r < 2; ++r) {
    std::getline(compare_rows, cline);
    std::getline(sweep_rows, sline);
    // compare: ...,ao_iterations,planning_time_s,wall_time_s ; sweep: 8,1,<compare less timings>,ceiling,mc...
    std::string expected = cline.substr(0, cline.rfind(','));
    expected = expected.substr(0, expected.rfind(','));
    EXPECT_EQ(sline.rfind("8,1," + expected + ",", 0), 0u) << sline << "\nvs\n" << expected;
  }

  // Two workers, and a resume from a checkpoint with its last line torn.
  const std::string ck =
      (std::filesystem::temp_directory_path() / ("uavsec_sweep_test." + std::to_string(::getpid()) + ".ckpt")).string();
  std::filesystem::remove(ck);
  o.checkpoint = ck;
  o.threads = 2;
  const SweepResults first = RunSweep(points, worlds, planners, o, d, "small", {}, {}, {});
  EXPECT_EQ(SweepCsv(axes, first.points), csv);
  EXPECT_EQ(SweepJson(axes, first.points, "small", SweepRunJson(o)), SweepJson(axes, whole.points, "small", SweepRunJson(o)));
  std::string text = Read(ck);
  text = text.substr(0, text.rfind('\n', text.size() - 2) + 1) + "{\"index\": 2, \"cs";  // the last point torn
  std::ofstream(ck, std::ios::trunc) << text;
  const SweepResults resumed = RunSweep(points, worlds, planners, o, d, "small", {}, {}, {});
  EXPECT_EQ(resumed.resumed_points, 2);
  EXPECT_EQ(SweepCsv(axes, resumed.points), csv);
  const std::string after = Read(ck);
  EXPECT_EQ(std::count(after.begin(), after.end(), '\n'), 2 + 3);
  // Another sweep (another seed) against the file: refused, naming it.
  SweepOptions other = o;
  other.seed = 2;
  const std::string d2 = SweepDescription(base, axes, planners, other);
  EXPECT_NE(ErrorOf([&] { RunSweep(points, worlds, planners, other, d2, "small", {}, {}, {}); }).find("written by another sweep"),
            std::string::npos);
  std::filesystem::remove(ck);
}

}  // namespace
}  // namespace uavsec
