#include "sim/io/report_json.hpp"

#include <nlohmann/json.hpp>
#include <gtest/gtest.h>

#include "planners/direct_path.hpp"
#include "sim/io/scenario_yaml.hpp"

namespace uavsec {
namespace {

TEST(ReportJsonTest, ScenarioJsonHasTheYamlLayout) {
  const nlohmann::json j = ScenarioToJson(PaperScenario());
  EXPECT_EQ(j["name"], "paper");
  EXPECT_EQ(j["jammer"]["nx"], 4);
  EXPECT_EQ(j["eve"]["radius_m"], 50.0);
  EXPECT_EQ(j["mission"]["start_m"], nlohmann::json({-100.0, 0.0, 50.0}));
  EXPECT_EQ(j["ma_rotation"]["initial_angles_rad"], nlohmann::json({0.0, 0.0, 0.0}));
  // Every schema key appears, none more.
  int keys = 0;
  ForEachScenarioKey(PaperScenario(), [&](const char*, const char*, const ScenarioValue&) { ++keys; });
  int json_keys = 0;
  for (const auto& [k, v] : j.items()) json_keys += v.is_object() ? static_cast<int>(v.size()) : 1;
  // Plus the environment's two obstacle lists, which are not flat keys.
  EXPECT_EQ(json_keys, keys + 2);
  EXPECT_TRUE(j["environment"]["boxes"].is_array());
  EXPECT_TRUE(j["environment"]["cylinders"].is_array());
}

TEST(ReportJsonTest, EvaluationTotalsAndSlotsRoundTripExactly) {
  const Scenario s = PaperScenario();
  const Evaluation ev = Evaluator(MakeWorld(s)).Evaluate(DirectPathPlan(s));
  const nlohmann::json j = nlohmann::json::parse(EvaluationToJson(ev).dump());
  EXPECT_TRUE(j["valid"]);
  ASSERT_EQ(j["slots"].size(), 40u);
  EXPECT_EQ(j["slots"][0]["n"], 1);
  EXPECT_EQ(j["slots"][39]["rate_user_bps_per_hz"].get<double>(), ev.slots[39].rate_user_bps_per_hz);
  EXPECT_EQ(j["totals"]["see_worst_bit_per_hz_per_j"].get<double>(), ev.totals.see_worst_bit_per_hz_per_j);
  EXPECT_EQ(j["totals"]["propulsion_energy_j"].get<double>(), ev.totals.propulsion_energy_j);
}

TEST(ReportJsonTest, SkippedWorstCaseIsNullAndInvalidPlanHasNoScores) {
  const Scenario s = PaperScenario();
  EvaluatorOptions o;
  o.worst_case = false;
  const nlohmann::json j = EvaluationToJson(Evaluator(MakeWorld(s), o).Evaluate(DirectPathPlan(s)));
  EXPECT_TRUE(j["slots"][0]["rate_eve_worst_bps_per_hz"].is_number());  // NaN in memory...
  EXPECT_TRUE(nlohmann::json::parse(j.dump())["slots"][0]["rate_eve_worst_bps_per_hz"].is_null());  // ...null on disk
  Plan bad = DirectPathPlan(s);
  bad.rows[2].w.setConstant(1.0);
  const nlohmann::json inv = EvaluationToJson(Evaluator(MakeWorld(s)).Evaluate(bad));
  EXPECT_FALSE(inv["valid"]);
  EXPECT_EQ(inv["violations"][0]["constraint"], "beam_norm");
  EXPECT_EQ(inv["violations"][0]["row"], 2);
  EXPECT_FALSE(inv.contains("slots"));
}

}  // namespace
}  // namespace uavsec
