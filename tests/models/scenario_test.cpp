#include "models/scenario.hpp"

#include <algorithm>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

bool HasIssue(const Scenario& s, const std::string& field) {
  const auto issues = s.Check();
  return std::any_of(issues.begin(), issues.end(), [&](const FieldIssue& i) { return i.field == field; });
}

TEST(ScenarioTest, PaperScenarioIsValidAndDerivesTableOneQuantities) {
  const Scenario s = PaperScenario();
  EXPECT_TRUE(s.Check().empty());
  EXPECT_DOUBLE_EQ(s.dt_s(), 1.0);
  EXPECT_EQ(s.num_ma_elements(), 16);
  EXPECT_DOUBLE_EQ(s.bs_height_m(), 12.5);
  EXPECT_NEAR(s.noise_eve_w(), 3.9810717055349695e-15, 1e-28);
}

TEST(ScenarioTest, EachRangeRuleNamesItsField) {
  struct Case {
    const char* field;
    void (*mutate)(Scenario&);
  };
  const Case cases[] = {
      {"radio.frequency_hz", [](Scenario& s) { s.radio.frequency_hz = 0; }},
      {"base_station.power_w", [](Scenario& s) { s.base_station.power_w = -1; }},
      {"base_station.position_m", [](Scenario& s) { s.base_station.position_m.z() = 0; }},
      {"base_station.num_antennas", [](Scenario& s) { s.base_station.num_antennas = 0; }},
      {"jammer.nx", [](Scenario& s) { s.jammer.nx = 0; }},
      {"jammer.power_w", [](Scenario& s) { s.jammer.power_w = -10; }},
      {"user.position_m", [](Scenario& s) { s.user.position_m.z() = 1.0; }},
      {"eve.radius_m", [](Scenario& s) { s.eve.radius_m = -0.1; }},
      {"path_loss.jammer_eve", [](Scenario& s) { s.path_loss.jammer_eve = 0; }},
      {"mission.num_slots", [](Scenario& s) { s.mission.num_slots = 0; }},
      {"mission.flight_time_s", [](Scenario& s) { s.mission.flight_time_s = 0; }},
      {"mission.start_m", [](Scenario& s) { s.mission.start_m.z() = 40; }},
      {"mission.end_m", [](Scenario& s) { s.mission.max_speed_mps = 9.0; }},  // 400 m > 9 * 40
      {"propulsion.v0_mps", [](Scenario& s) { s.propulsion.v0_mps = -1; }},
      {"ma_rotation.omega_x_rad_per_s", [](Scenario& s) { s.ma_rotation.omega_x_rad_per_s = 0; }},
      {"ma_rotation.initial_angles_rad", [](Scenario& s) { s.initial_angles_rad.x() = 2.0; }},
      {"ma_rotation.initial_angles_rad", [](Scenario& s) { s.initial_angles_rad.y() = 0.1; }},
  };
  for (const Case& c : cases) {
    Scenario s = PaperScenario();
    c.mutate(s);
    EXPECT_TRUE(HasIssue(s, c.field)) << c.field;
    EXPECT_EQ(s.Check().size(), 1u) << c.field;
    EXPECT_THROW(s.Validate(), std::invalid_argument);
  }
}

TEST(ScenarioTest, MissionExactlyAtTheSpeedLimitIsPossible) {
  Scenario s = PaperScenario();
  s.mission.max_speed_mps = 10.0;  // 400 m in 40 s
  EXPECT_TRUE(s.Check().empty());
}

TEST(ScenarioTest, NonFiniteValuesAreRejected) {
  Scenario s = PaperScenario();
  s.radio.noise_user_dbm = std::numeric_limits<double>::quiet_NaN();
  s.eve.nominal_position_m.x() = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(HasIssue(s, "radio.noise_user_dbm"));
  EXPECT_TRUE(HasIssue(s, "eve.nominal_position_m"));
}

TEST(ScenarioTest, NoiseThatUnderflowsToZeroWattsIsRejected) {
  // -4000 dBm is 1e-403 W: 0 in a double, a division by zero in every SINR.
  Scenario s = PaperScenario();
  s.radio.noise_eve_dbm = -4000.0;
  s.radio.noise_user_dbm = 400.0;  // 1e37 W: finite, but past any receiver
  EXPECT_TRUE(HasIssue(s, "radio.noise_eve_dbm"));
  EXPECT_TRUE(HasIssue(s, "radio.noise_user_dbm"));
  s.radio.noise_eve_dbm = kMinNoiseDbm;
  s.radio.noise_user_dbm = kMaxNoiseDbm;
  EXPECT_TRUE(s.Check().empty());
  EXPECT_GT(s.noise_eve_w(), 0.0);
}

}  // namespace
}  // namespace uavsec
