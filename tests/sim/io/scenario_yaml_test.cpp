#include "sim/io/scenario_yaml.hpp"

#include <fstream>
#include <regex>
#include <sstream>

#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sim/io/input_error.hpp"
#include "sim/io/report_json.hpp"
#include "tests/sim/io/io_test_helpers.hpp"

namespace uavsec {
namespace {

std::string PaperText() { return testing::SourceText("scenarios/paper.yaml"); }

// Loads `text` and returns the error message (fails the test if it loads).
std::string ErrorOf(const std::string& text) {
  try {
    LoadScenarioYaml(text, "s.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

// 1-based line of the first occurrence of `needle` in the paper file.
int LineOf(const std::string& needle) {
  const std::string text = PaperText();
  const auto pos = text.find(needle);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
}

TEST(ScenarioYamlTest, PaperFileEqualsBuiltInScenario) {
  const Scenario file = LoadScenarioFile(std::string(UAVSEC_SOURCE_DIR) + "/scenarios/paper.yaml");
  EXPECT_EQ(ScenarioToYaml(file), ScenarioToYaml(PaperScenario()));
}

TEST(ScenarioYamlTest, RoundTripIsExact) {
  Scenario s = PaperScenario();
  s.name = "odd numbers";
  s.radio.frequency_hz = 27.999999999999996e9;
  s.eve.radius_m = 0.1 + 0.2;  // not representable in short decimal form
  s.initial_angles_rad = {0.123456789012345678, 0.0, -1.0 / 3.0};
  const std::string yaml = ScenarioToYaml(s);
  EXPECT_EQ(ScenarioToYaml(LoadScenarioYaml(yaml, "rt")), yaml);
  const Scenario back = LoadScenarioYaml(yaml, "rt");
  EXPECT_EQ(back.eve.radius_m, s.eve.radius_m);
  EXPECT_EQ(back.initial_angles_rad, s.initial_angles_rad);
  EXPECT_EQ(back.radio.frequency_hz, s.radio.frequency_hz);
}

TEST(ScenarioYamlTest, UnknownKeyIsNamedWithLineColumnAndSuggestion) {
  const std::string msg = ErrorOf(Replace(PaperText(), "  frequency_hz:", "  frequncy_hz:"));
  EXPECT_EQ(msg.substr(0, msg.find('\n')),
            "s.yaml:" + std::to_string(LineOf("  frequency_hz:")) +
                ":3: error: unknown key 'radio.frequncy_hz'; did you mean 'radio.frequency_hz'?");
  // The misspelt key also leaves the real one missing.
  EXPECT_NE(msg.find("missing required key 'radio.frequency_hz'"), std::string::npos) << msg;
}

TEST(ScenarioYamlTest, UnknownSectionListsTheValidOnes) {
  const std::string msg = ErrorOf(PaperText() + "weather:\n  wind_mps: 3\n");
  EXPECT_NE(msg.find("unknown key 'weather'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("valid keys here: name, radio, base_station"), std::string::npos) << msg;
}

TEST(ScenarioYamlTest, MissingKeyIsNamed) {
  const std::string msg = ErrorOf(Replace(PaperText(), "  radius_m: 50.0", ""));
  EXPECT_NE(msg.find("error: missing required key 'eve.radius_m'"), std::string::npos) << msg;
  const std::string sec = ErrorOf(Replace(PaperText(), "user:\n", "userx:\n"));
  EXPECT_NE(sec.find("missing section 'user'"), std::string::npos) << sec;
}

TEST(ScenarioYamlTest, OptionalKeysTakeDocumentedDefaults) {
  std::string text = Replace(PaperText(), "  omega_x_rad_per_s: 3.141592653589793", "");
  text = Replace(text, "  initial_angles_rad: [0.0, 0.0, 0.0]", "");
  const Scenario s = LoadScenarioYaml(text, "s.yaml");
  EXPECT_DOUBLE_EQ(s.ma_rotation.omega_x_rad_per_s, 3.141592653589793);
  EXPECT_TRUE(s.initial_angles_rad.isZero(0));
}

TEST(ScenarioYamlTest, WrongTypeIsNamedWithItsPosition) {
  const std::string msg = ErrorOf(Replace(PaperText(), "num_slots: 40 ", "num_slots: forty "));
  EXPECT_NE(msg.find("s.yaml:" + std::to_string(LineOf("num_slots: 40")) +
                     ":14: error: 'mission.num_slots' must be an integer, found 'forty'"),
            std::string::npos)
      << msg;
  EXPECT_NE(ErrorOf(Replace(PaperText(), "num_slots: 40 ", "num_slots: 4.5 ")).find("must be an integer"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(PaperText(), "power_w: 10.0", "power_w: ten")).find("'jammer.power_w' must be a number"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(PaperText(), "[100.0, 150.0, 0.0]", "[100.0, 150.0]"))
                .find("'user.position_m' must be a list of 3 numbers"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(PaperText(), "radio:\n", "radio: 3\nxradio:\n")).find("'radio' must be a mapping"),
            std::string::npos);
}

TEST(ScenarioYamlTest, NanAndInfinityAreRejected) {
  EXPECT_NE(ErrorOf(Replace(PaperText(), "radius_m: 50.0", "radius_m: .nan"))
                .find("'eve.radius_m' = .nan: must be a finite number"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Replace(PaperText(), "power_w: 100.0", "power_w: .inf")).find("must be a finite number"),
            std::string::npos);
}

TEST(ScenarioYamlTest, OutOfRangeValuesAreNamedWithPosition) {
  struct Case {
    const char* from;
    const char* to;
    const char* expected;
    const char* at = nullptr;  // the line the message must point to, if not `from`'s
  };
  const Case cases[] = {
      {"power_w: 100.0", "power_w: -5", "base_station.power_w = -5: must be >= 0"},
      {"radius_m: 50.0", "radius_m: -1", "eve.radius_m = -1: must be >= 0"},
      {"nx: 4 ", "nx: 0 ", "jammer.nx = 0: must be >= 1"},
      {"num_slots: 40 ", "num_slots: 0 ", "mission.num_slots = 0: must be >= 1"},
      {"flight_time_s: 40.0", "flight_time_s: 0", "mission.flight_time_s = 0: must be > 0 (the slot length dt"},
      {"max_speed_mps: 15.0", "max_speed_mps: 5.0",
       "mission.end_m = |end_m - start_m| = 400 m: impossible mission: must be <= max_speed_mps * flight_time_s = 200 m",
       "end_m:"},
      {"initial_angles_rad: [0.0, 0.0, 0.0]", "initial_angles_rad: [2.0, 0.0, 0.0]", "must lie in [-pi/2, pi/2]"},
  };
  for (const Case& c : cases) {
    const std::string msg = ErrorOf(Replace(PaperText(), c.from, c.to));
    EXPECT_NE(msg.find(c.expected), std::string::npos) << msg;
    const int line = LineOf(c.at ? c.at : c.from);
    EXPECT_EQ(msg.rfind("s.yaml:" + std::to_string(line) + ":", 0), 0u) << msg;
  }
}

TEST(ScenarioYamlTest, DuplicateKeyAndSyntaxErrorsArePositioned) {
  const std::string dup = ErrorOf(Replace(PaperText(), "  radius_m: 50.0", "  radius_m: 50.0\n  radius_m: 20.0"));
  EXPECT_NE(dup.find("duplicate key 'eve.radius_m'"), std::string::npos) << dup;
  const std::string syntax = ErrorOf("radio: [1, 2\n");
  EXPECT_TRUE(std::regex_search(syntax, std::regex("^s\\.yaml:\\d+:\\d+: error: YAML syntax error"))) << syntax;
  EXPECT_NE(ErrorOf("- 1\n- 2\n").find("must be a YAML mapping"), std::string::npos);
}

TEST(ScenarioYamlTest, EveryProblemIsListed) {
  std::string text = Replace(PaperText(), "radius_m: 50.0", "radius_m: -1");
  text = Replace(text, "power_w: 100.0", "power_w: -2");
  const std::string msg = ErrorOf(text);
  EXPECT_NE(msg.find("eve.radius_m"), std::string::npos);
  EXPECT_NE(msg.find("base_station.power_w"), std::string::npos);
}

TEST(ScenarioYamlTest, MissingFileIsAnInputError) {
  EXPECT_THROW(LoadScenarioFile("/nonexistent/s.yaml"), InputError);
}

}  // namespace
}  // namespace uavsec

namespace uavsec {
namespace {

// The obstacle lists go through one key table for the loader and both
// writers: the YAML and the JSON show the urban file's buildings as written
// there, and a round trip keeps them exactly.
TEST(ScenarioYamlTest, ObstaclesRoundTripThroughTheOneTable) {
  const Scenario city = LoadScenarioFile(std::string(UAVSEC_SOURCE_DIR) + "/scenarios/urban.yaml");
  const std::string yaml = ScenarioToYaml(city);
  EXPECT_NE(yaml.find("  boxes:                            # optional: buildings {min_xy_m: [x, y], max_xy_m: [x, y], "
                      "height_m: h} [m]\n"
                      "    - {min_xy_m: [40, -15], max_xy_m: [70, 15], height_m: 70}\n"
                      "    - {min_xy_m: [130, 35], max_xy_m: [190, 48], height_m: 30}\n"
                      "    - {min_xy_m: [105, 135], max_xy_m: [120, 160], height_m: 25}\n"
                      "  cylinders:                        # optional: towers {center_xy_m: [x, y], radius_m: r, "
                      "height_m: h} [m]\n"
                      "    - {center_xy_m: [230, -8], radius_m: 6, height_m: 60}\n"),
            std::string::npos)
      << yaml;
  EXPECT_EQ(ScenarioToYaml(LoadScenarioYaml(yaml, "shown.yaml")), yaml);
  const nlohmann::json j = ScenarioToJson(city);
  EXPECT_EQ(j["environment"]["boxes"][0],
            nlohmann::json({{"min_xy_m", {40.0, -15.0}}, {"max_xy_m", {70.0, 15.0}}, {"height_m", 70.0}}));
  EXPECT_EQ(j["environment"]["cylinders"][0],
            nlohmann::json({{"center_xy_m", {230.0, -8.0}}, {"radius_m", 6.0}, {"height_m", 60.0}}));
  EXPECT_EQ(j["environment"]["boxes"].size(), 3u);
}

}  // namespace
}  // namespace uavsec

namespace uavsec {
namespace {

// The fingerprint says whether two scenarios describe the same mission: the
// name does not count, every key and obstacle does.
TEST(ScenarioYamlTest, TheFingerprintSeesEveryKeyButTheName) {
  const Scenario paper = PaperScenario();
  const std::string fp = ScenarioFingerprint(paper);
  ASSERT_EQ(fp.size(), 16u);
  EXPECT_EQ(fp.find_first_not_of("0123456789abcdef"), std::string::npos) << fp;
  Scenario renamed = paper;
  renamed.name = "mine";
  EXPECT_EQ(ScenarioFingerprint(renamed), fp);
  EXPECT_EQ(ScenarioFingerprint(LoadScenarioYaml(ScenarioToYaml(paper), "shown")), fp);
  int keys = 0;
  ForEachScenarioKey(paper, [&](const char* section, const char* key, const ScenarioValue&) {
    if (!*section && std::string(key) == "name") return;
    ++keys;
  });
  EXPECT_GT(keys, 40);
  Scenario s = paper;
  s.jammer.power_w *= std::nextafter(1.0, 2.0);  // one ulp
  EXPECT_NE(ScenarioFingerprint(s), fp);
  s = paper;
  s.mission.start_m.y() = 1e-9;
  s.mission.end_m.y() = 1e-9;
  EXPECT_NE(ScenarioFingerprint(s), fp);
  s = paper;
  s.environment.boxes.push_back({{40.0, -15.0}, {70.0, 15.0}, 70.0});
  const std::string with_box = ScenarioFingerprint(s);
  EXPECT_NE(with_box, fp);
  s.environment.boxes[0].height_m = 71.0;
  EXPECT_NE(ScenarioFingerprint(s), with_box);
}

}  // namespace
}  // namespace uavsec
