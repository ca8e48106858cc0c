// uavsec scenario show | check.

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>

#include "sim/io/map_io.hpp"
#include "sim/io/scenario_yaml.hpp"
#include "tools/cli_common.hpp"

namespace uavsec::cli {
namespace {

struct ScenarioArgs {
  std::string show_path, check_path;
  std::vector<std::string> show_sets, check_sets;
  CLI::App* show{nullptr};
};

int RunScenario(const ScenarioArgs& a) {
  if (a.show->parsed()) {
    Scenario shown = LoadScenarioOrBuiltIn(a.show_path, a.show_sets).scenario();
    // The built-in scenario is where users start their own: a copy (changed
    // or not) must not pass for the paper's (outputs and plan files record
    // the name), unless --set name=... says otherwise.
    const bool named = std::any_of(a.show_sets.begin(), a.show_sets.end(),
                                   [](const std::string& s) { return s.rfind("name=", 0) == 0; });
    if (a.show_path.empty() && !named) shown.name = "my-scenario";
    std::cout << ScenarioToYaml(shown);
    return kExitOk;
  }
  // The world, not only the file: a map file that cannot be read is an error too.
  const World world = LoadScenarioOrBuiltIn(a.check_path, a.check_sets).world;
  const Scenario& s = world.scenario();
  const Scenario paper = PaperScenario();
  std::cout << a.check_path << ": ok (scenario '" << s.name << "', fingerprint " << ScenarioFingerprint(s) << ")\n";
  // What the commands will need (sim/drivers/memory_estimate.hpp), so that
  // a large mission can be sized before it is started.
  const MemoryEstimate one = EstimateMemory(world, {.runs_at_once = 1, .plans_kept = 0, .worst_case_searches = 1});
  const MemoryEstimate five = EstimateMemory(world, {.runs_at_once = 1, .plans_kept = 4, .worst_case_searches = 1});
  std::cout << "memory: about " << FormatBytes(one.total_bytes()) << " for uavsec run or eval, "
            << FormatBytes(five.total_bytes()) << " for a compare of five planners; "
            << FormatBytes(MemoryForThisRun()) << " available now\n";
  if (s.name == paper.name && ScenarioFingerprint(s) != ScenarioFingerprint(paper)) {
    std::cerr << "uavsec scenario check: warning: " << a.check_path << " is named '" << paper.name
              << "' but is not the paper's scenario (its fingerprint " << ScenarioFingerprint(paper)
              << "): give it its own name, or its outputs will pass for the paper's\n";
  }
  return kExitOk;
}

}  // namespace

Command AddScenarioCommand(CLI::App& app) {
  auto a = std::make_shared<ScenarioArgs>();
  CLI::App* scen = app.add_subcommand("scenario", "Check or print a scenario");
  scen->require_subcommand(1);
  a->show = scen->add_subcommand("show", "Print the scenario as resolved (every key, defaults filled in)");
  a->show->add_option("scenario", a->show_path, "SCENARIO.yaml (default: built-in paper scenario)");
  AddSetOption(a->show, a->show_sets);
  a->show->footer(
      "Examples:\n"
      "  uavsec scenario show > my.yaml    # a complete file to edit\n"
      "  uavsec scenario show scenarios/urban.yaml --set jammer.nx=8 --set jammer.ny=8   # the changed scenario\n");
  CLI::App* check = scen->add_subcommand("check", "Validate a scenario file; exit 2 with every problem listed");
  check->add_option("scenario", a->check_path, "SCENARIO.yaml")->required();
  AddSetOption(check, a->check_sets);
  check->footer("Example:\n  uavsec scenario check scenarios/paper.yaml\n");
  return {scen, [a] { return RunScenario(*a); }};
}

}  // namespace uavsec::cli
