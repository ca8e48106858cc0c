#include "sim/io/scenario_settings.hpp"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "sim/io/input_error.hpp"
#include "sim/io/scenario_yaml.hpp"
#include "tests/sim/io/io_test_helpers.hpp"

namespace uavsec {
namespace {

std::string PaperText() { return testing::SourceText("scenarios/paper.yaml"); }

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

Scenario Paper() { return LoadScenarioYaml(PaperText(), "paper.yaml"); }

std::string OneProblem(const std::vector<ScenarioSetting>& settings) {
  Scenario s = Paper();
  const std::vector<std::string> problems = ApplyScenarioSettings(s, settings);
  EXPECT_EQ(problems.size(), 1u);
  return problems.empty() ? "" : problems.front();
}

// A setting means what the same edit of the file means.
TEST(ScenarioSettingsTest, EqualsTheEditedFile) {
  const std::string text = PaperText();
  struct Case {
    ScenarioSetting setting;
    std::string from, to;
  };
  const Case cases[] = {
      {{"jammer.power_w", "5"}, "power_w: 10.0", "power_w: 5"},
      {{"jammer.nx", "2"}, "nx: 4", "nx: 2"},
      {{"jammer.ny", " +2 "}, "ny: 4", "ny: 2"},
      {{"eve.nominal_position_m[0]", "120.5"}, "[150.0, 100.0, 0.0]", "[120.5, 100.0, 0.0]"},
      {{"eve.nominal_position_m", "[140, 90, 0]"}, "[150.0, 100.0, 0.0]", "[140, 90, 0]"},
      {{"mission.flight_time_s", "+6.0e1"}, "flight_time_s: 40.0", "flight_time_s: 60"},
      {{"name", "mine"}, "name: paper", "name: mine"},
  };
  for (const Case& c : cases) {
    const Scenario edited = LoadScenarioYaml(Replace(text, c.from, c.to), "edited.yaml");
    const Scenario set = WithScenarioSettings(Paper(), {c.setting});
    EXPECT_EQ(ScenarioToYaml(set), ScenarioToYaml(edited)) << c.setting.key << "=" << c.setting.value;
  }
}

// Every key the schema has can be set: to its own value, the scenario stays
// the same (the writer's text of each value reads back exactly).
TEST(ScenarioSettingsTest, EveryKeyReachable) {
  const Scenario paper = Paper();
  const std::vector<std::string> keys = ScenarioKeyPaths();
  ASSERT_GT(keys.size(), 40u);
  int reached = 0;
  ForEachScenarioKey(paper, [&](const char* section, const char* key, const ScenarioValue& value) {
    const std::string path = *section ? std::string(section) + "." + key : std::string(key);
    EXPECT_NE(std::find(keys.begin(), keys.end(), path), keys.end()) << path;
    std::ostringstream text;
    text.precision(17);
    if (const auto* d = std::get_if<double>(&value)) text << *d;
    else if (const auto* i = std::get_if<int>(&value)) text << *i;
    else if (const auto* str = std::get_if<std::string>(&value)) text << *str;
    else {
      const auto& q = std::get<Eigen::Vector3d>(value);
      text << "[" << q.x() << ", " << q.y() << ", " << q.z() << "]";
    }
    Scenario s = paper;
    EXPECT_EQ(SetScenarioKey(s, path, text.str()), "") << path;
    EXPECT_EQ(ScenarioFingerprint(s), ScenarioFingerprint(paper)) << path << "=" << text.str();
    ++reached;
  });
  // Six keys are [x, y, z] (q_B, q_u, the nominal eve, q_I, q_F and phi[0]), three coordinates each.
  EXPECT_EQ(reached + 3 * 6, static_cast<int>(keys.size()));
}

TEST(ScenarioSettingsTest, BadValuesNamed) {
  EXPECT_EQ(OneProblem({{"jammer.power", "5"}}), "unknown scenario key 'jammer.power'; did you mean 'jammer.power_w'?");
  EXPECT_EQ(OneProblem({{"jammer.nx", "2.5"}}), "'jammer.nx' must be an integer, found '2.5'");
  EXPECT_EQ(OneProblem({{"jammer.power_w", "nan"}}), "'jammer.power_w' must be a finite number, found 'nan'");
  EXPECT_EQ(OneProblem({{"jammer.power_w", "inf"}}), "'jammer.power_w' must be a finite number, found 'inf'");
  EXPECT_EQ(OneProblem({{"jammer.power_w", ""}}), "'jammer.power_w' must be a finite number, found ''");
  EXPECT_EQ(OneProblem({{"jammer.power_w", "5W"}}), "'jammer.power_w' must be a finite number, found '5W'");
  EXPECT_EQ(OneProblem({{"jammer.power_w", "+-5"}}), "'jammer.power_w' must be a finite number, found '+-5'");
  EXPECT_EQ(OneProblem({{"jammer.nx", "+-4"}}), "'jammer.nx' must be an integer, found '+-4'");
  EXPECT_EQ(OneProblem({{"jammer.power_w[0]", "5"}}), "'jammer.power_w' is not a position: it has no [0]");
  EXPECT_EQ(OneProblem({{"eve.nominal_position_m[3]", "5"}}),
            "'eve.nominal_position_m[3]': a coordinate is written [0], [1] or [2]");
  EXPECT_EQ(OneProblem({{"eve.nominal_position_m", "[1, 2]"}}),
            "'eve.nominal_position_m' must be a position [x, y, z] of 3 finite numbers, found '[1, 2]'");
  EXPECT_EQ(OneProblem({{"environment.boxes", "[]"}}),
            "'environment.boxes' is a list of obstacles: edit it in the scenario file");
  // The type is right, the scenario's rule is not.
  EXPECT_EQ(OneProblem({{"jammer.nx", "0"}}), "jammer.nx = 0: must be >= 1");
  EXPECT_NE(OneProblem({{"mission.flight_time_s", "10"}}).find("impossible mission"), std::string::npos);
}

TEST(ScenarioSettingsTest, ThrowsWithWhereAndEveryProblem) {
  try {
    WithScenarioSettings(Paper(), {{"jammer.nx", "x"}, {"jammer.ny", "y"}}, "--set");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--set jammer.nx=x jammer.ny=y: 'jammer.nx' must be an integer, found 'x'\n"
              "--set jammer.nx=x jammer.ny=y: 'jammer.ny' must be an integer, found 'y'");
  }
  EXPECT_THROW(ParseScenarioSetting("jammer.nx"), InputError);
  EXPECT_THROW(ParseScenarioSetting("=4"), InputError);
  const ScenarioSetting s = ParseScenarioSetting("name=a=b");
  EXPECT_EQ(s.key, "name");
  EXPECT_EQ(s.value, "a=b");
}

}  // namespace
}  // namespace uavsec
