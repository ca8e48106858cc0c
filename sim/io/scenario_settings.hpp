#pragma once
/// @file
/// Changes to a scenario given on the command line instead of in its file:
/// `--set KEY=VALUE` on every command that takes a scenario, and each point
/// of `uavsec sweep`. KEY is the YAML path of a schema key
/// (`jammer.power_w`, `eve.nominal_position_m[0]`, docs/scenario.md); the
/// value is typed as the schema types the key, and the changed scenario must
/// pass every rule a file must (Scenario::Check()).

#include <string>
#include <vector>

#include "models/scenario.hpp"

namespace uavsec {

/// One KEY=VALUE.
struct ScenarioSetting {
  std::string key;
  std::string value;
};

/// "KEY=VALUE" (split at the first '='). @throws InputError naming `flag`
/// ("--set 'x': expected KEY=VALUE") for an item without a key.
ScenarioSetting ParseScenarioSetting(const std::string& item, const std::string& flag = "--set");

/// Applies `settings` in order to `scenario` and returns what is wrong with
/// the result, one message per problem ("jammer.nx = 0: must be >= 1",
/// "'jammer.power_w' must be a finite number, found 'abc'", an unknown key
/// with the nearest valid one); empty if the scenario is valid.
std::vector<std::string> ApplyScenarioSettings(Scenario& scenario, const std::vector<ScenarioSetting>& settings);

/// The scenario with `settings` applied. @throws InputError listing every
/// problem, each line prefixed by `where` and the settings ("--set
/// mission.flight_time_s=5: mission.flight_time_s = 5: ...").
Scenario WithScenarioSettings(Scenario scenario, const std::vector<ScenarioSetting>& settings,
                              const std::string& where = "--set");

/// "KEY=VALUE KEY=VALUE" for messages and the outputs' record of the scenario.
std::string DescribeSettings(const std::vector<ScenarioSetting>& settings);

}  // namespace uavsec
