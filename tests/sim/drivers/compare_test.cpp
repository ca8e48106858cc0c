#include "sim/drivers/compare.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>  // getpid: the BLAS variants of a suite run concurrently

#include "planners/registry.hpp"

namespace uavsec {
namespace {

std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Ten 4-s slots of the paper scenario: quick, and the straight line is
// still 40 m per slot <= V_max dt = 60 m.
Scenario SmallScenario() {
  Scenario s = PaperScenario();
  s.mission.num_slots = 10;
  return s;
}

TEST(CompareTest, RunsEveryPlannerAndWritesTheTableFiles) {
  const Scenario s = SmallScenario();
  std::vector<CompareEntry> entries;
  entries.push_back({MakeBuiltInPlanner("straight", {{"beam", "eve"}}), {{"beam", "eve"}}, ""});
  entries.push_back({MakeBuiltInPlanner("direct", {{"max_iterations", "2"}}), {{"max_iterations", "2"}}, ""});
  EngineOptions engine;
  engine.evaluator.worst_case = false;  // the layout is under test here, not the search
  std::vector<std::string> seen;
  const Comparison c = RunComparison(MakeWorld(s), entries, engine, [&](const std::string& n) { seen.push_back(n); });
  EXPECT_EQ(seen, (std::vector<std::string>{"straight", "direct"}));
  ASSERT_EQ(c.planners.size(), 2u);
  EXPECT_TRUE(c.all_ok());
  EXPECT_NEAR(c.planners[0].path_length_m, 400.0, 1e-9);  // |q_F - q_I|
  EXPECT_TRUE(c.planners[0].run.iterations.empty());
  ASSERT_FALSE(c.planners[1].run.iterations.empty());
  EXPECT_LE(c.planners[1].run.iterations.back().iteration, 2);
  EXPECT_DOUBLE_EQ(c.ceiling.see_bit_per_hz_per_j, ComputeSeeCeiling(SlotScorer(MakeWorld(s))).see_bit_per_hz_per_j);

  const auto dir = std::filesystem::temp_directory_path() / ("uavsec_compare_test." + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  WriteComparison(dir.string(), c, s, "small", engine);
  const std::string csv = Read(dir / "compare.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3);
  EXPECT_EQ(csv.rfind("planner,status,see_bound_bit_per_hz_per_j", 0), 0u);
  const nlohmann::json j = nlohmann::json::parse(Read(dir / "compare.json"));
  ASSERT_EQ(j["planners"].size(), 2u);
  EXPECT_EQ(j["planners"][0]["name"], "straight");
  EXPECT_EQ(j["planners"][1]["dir"], "direct");
  EXPECT_DOUBLE_EQ(j["planners"][1]["see_bound_bit_per_hz_per_j"].get<double>(),
                   c.planners[1].run.planned.totals.see_bound_bit_per_hz_per_j);
  EXPECT_TRUE(j["planners"][1]["see_worst_bit_per_hz_per_j"].is_null());  // bound only
  EXPECT_EQ(j["nodes"]["eve_radius_m"], 50.0);
  for (const char* f : {"plan.csv", "flown.csv", "slots.csv", "summary.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "straight" / f)) << f;
    EXPECT_TRUE(std::filesystem::exists(dir / "direct" / f)) << f;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "straight" / "iterations.csv"));
  const std::string its = Read(dir / "direct" / "iterations.csv");
  EXPECT_EQ(std::count(its.begin(), its.end(), '\n'), 1 + static_cast<long>(c.planners[1].run.iterations.size()));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace uavsec
