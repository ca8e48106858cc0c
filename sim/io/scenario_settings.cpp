#include "sim/io/scenario_settings.hpp"

#include "models/validation.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/scenario_yaml.hpp"

namespace uavsec {

ScenarioSetting ParseScenarioSetting(const std::string& item, const std::string& flag) {
  const std::size_t eq = item.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(flag + " '" + item + "': expected KEY=VALUE (a scenario key such as jammer.power_w=5)");
  }
  return {item.substr(0, eq), item.substr(eq + 1)};
}

std::vector<std::string> ApplyScenarioSettings(Scenario& scenario, const std::vector<ScenarioSetting>& settings) {
  std::vector<std::string> problems;
  for (const ScenarioSetting& s : settings) {
    if (std::string why = SetScenarioKey(scenario, s.key, s.value); !why.empty()) problems.push_back(std::move(why));
  }
  // A value of the wrong type left the scenario as it was: its rules would
  // be about the old value.
  if (!problems.empty()) return problems;
  for (const FieldIssue& issue : scenario.Check()) problems.push_back(issue.field + " = " + issue.value + ": " + issue.rule);
  return problems;
}

std::string DescribeSettings(const std::vector<ScenarioSetting>& settings) {
  std::string out;
  for (const ScenarioSetting& s : settings) out += (out.empty() ? "" : " ") + s.key + "=" + s.value;
  return out;
}

Scenario WithScenarioSettings(Scenario scenario, const std::vector<ScenarioSetting>& settings, const std::string& where) {
  const std::vector<std::string> problems = ApplyScenarioSettings(scenario, settings);
  if (problems.empty()) return scenario;
  const std::string prefix = where + " " + DescribeSettings(settings) + ": ";
  std::string msg;
  for (const std::string& p : problems) msg += (msg.empty() ? "" : "\n") + prefix + p;
  throw InputError(msg);
}

}  // namespace uavsec
