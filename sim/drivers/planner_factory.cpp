#include "sim/drivers/planner_factory.hpp"

#include <stdexcept>

#include "planners/registry.hpp"
#include "sim/drivers/plugin_loader.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/plan_csv.hpp"

namespace uavsec {
namespace {

void RequireTakesInitialPlan(const Planner& planner) {
  if (!planner.TakesInitialPlan()) {
    throw InputError("planner '" + planner.name() + "' has no option 'init' (it does not start from a plan)");
  }
}

}  // namespace

std::unique_ptr<Planner> MakePlanner(const std::string& name, PlannerOptions options, const std::string& plugin_path,
                                     const World& world) {
  const Scenario& scenario = world.scenario();
  std::string init_path;
  if (auto it = options.find("init"); it != options.end()) {
    init_path = it->second;
    options.erase(it);
    if (init_path.empty()) throw InputError("planner '" + name + "': option init= needs a plan file (init=PLAN.csv)");
  }
  std::unique_ptr<Planner> planner;
  try {
    planner = plugin_path.empty() ? MakeBuiltInPlanner(name, options) : LoadPluginPlanner(plugin_path, name, options);
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  if (!init_path.empty()) {
    RequireTakesInitialPlan(*planner);  // before the file is read: that error first
    SetCheckedInitialPlan(*planner, ReadPlanCsv(init_path, scenario.num_ma_elements(), scenario.mission.num_slots),
                          world, "init plan " + init_path);
  }
  return planner;
}

void SetCheckedInitialPlan(Planner& planner, Plan plan, const World& world, const std::string& what) {
  RequireTakesInitialPlan(planner);
  const std::vector<PlanViolation> bad = FindPlanViolations(world, plan);
  if (!bad.empty()) {
    throw InputError("planner '" + planner.name() + "': " + what + " violates the scenario's constraints:\n" +
                     FormatViolations(bad));
  }
  planner.SetInitialPlan(std::move(plan));
}

}  // namespace uavsec
