// uavsec plan straight: write the straight-line plan of a scenario.

#include <iostream>
#include <memory>
#include <string>

#include "planners/direct_path.hpp"
#include "sim/io/plan_csv.hpp"
#include "tools/cli_common.hpp"

namespace uavsec::cli {
namespace {

struct PlanArgs {
  std::string scenario_path, out_path;
  std::vector<std::string> sets;
};

int RunPlanStraight(const PlanArgs& a) {
  RequireDistinct(a.out_path, {a.scenario_path});
  const LoadedScenario loaded = LoadScenarioOrBuiltIn(a.scenario_path, a.sets);
  // No planning, no scoring: the plan alone, as a finished one.
  RequireMemory(loaded.world, {.runs_at_once = 0, .plans_kept = 1, .worst_case_searches = 0}, "plan straight");
  const PlanOrigin origin = PlanOriginOf(loaded.scenario());
  WritePlanCsv(a.out_path, DirectPathPlan(loaded.scenario()), &origin);
  std::cout << "wrote " << a.out_path << " (straight line, " << loaded.scenario().mission.num_slots << " slots, "
            << loaded.source << ")\n";
  return kExitOk;
}

}  // namespace

Command AddPlanCommand(CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* plan = app.add_subcommand("plan", "Write a plan file from a built-in planner");
  plan->require_subcommand(1);
  CLI::App* straight = plan->add_subcommand("straight", "Straight line q_I -> q_F at constant speed, angles fixed, no jamming");
  straight->add_option("scenario", a->scenario_path, "SCENARIO.yaml (default: built-in paper scenario)");
  AddSetOption(straight, a->sets);
  straight->add_option("--out", a->out_path, "Plan CSV to write")->required()->option_text("FILE")->check(NonEmptyPath());
  straight->footer("Example:\n  uavsec plan straight --out straight.csv && uavsec eval straight.csv\n");
  return {plan, [a] { return RunPlanStraight(*a); }};
}

}  // namespace uavsec::cli
