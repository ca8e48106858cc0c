// uavsec compare: several planners head to head on one scenario.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "sim/drivers/compare.hpp"
#include "sim/io/output_folder.hpp"
#include "tools/cli_common.hpp"
#include "tools/report_table.hpp"

namespace uavsec::cli {
namespace {

struct CompareArgs : PlannerListArgs, EvaluationArgs {};

int RunCompare(const CompareArgs& a) {
  const LoadedScenario loaded = LoadScenarioOrBuiltIn(a.scenario_path, a.sets);
  std::vector<CompareEntry> entries;
  for (const PlannerRequest& r : ParsePlannerRequests("compare", a.planners, a.options, a.plugin)) {
    std::unique_ptr<Planner> planner = MakeRequestedPlanner(r, loaded.world, a.seed);
    entries.push_back({std::move(planner), r.options, r.plugin});
  }
  // The planners run one after the other; the last runs while the others'
  // results are held.
  RequireMemory(loaded.world,
                {.runs_at_once = 1, .plans_kept = static_cast<int>(entries.size()) - 1,
                 .worst_case_searches = a.bound_only ? 0 : 1},
                "compare");
  // Only now, with every planner built and every option accepted, touch the disk.
  const OutputFolder folder = OutputFolder::Claim("compare", a.out_dir, a.force);
  EngineOptions engine_options;
  engine_options.evaluator.worst_case = !a.bound_only;
  engine_options.evaluator.certify = a.certify;
  const bool show_progress = !a.quiet && ::isatty(STDERR_FILENO);
  const Comparison c = RunComparison(loaded.world, entries, engine_options, [&](const std::string& n) {
    if (show_progress) std::fprintf(stderr, "compare: running %s ...\n", n.c_str());
  });
  WriteComparison(a.out_dir, c, loaded.scenario(), loaded.source, engine_options);
  if (!a.quiet) {
    std::cout << "compare on " << loaded.source << " (seed " << a.seed << "):\n";
    PrintComparisonTable(std::cout, c, a.wide);
    std::cout << "wrote " << a.out_dir << "/compare.csv, compare.json and one folder per planner\n";
  }
  int status = c.all_ok() ? kExitOk : kExitFailed;
  if (!c.all_ok()) std::cerr << "uavsec compare: at least one planner failed (see the table and compare.json)\n";
  if (a.no_plots) {
    folder.Finish();  // an earlier run's figures would no longer match the data: removed
    return status;
  }
  const int plot = RunPlotTool("compare", a.out_dir);
  if (plot == 0) {
    folder.Finish({"energy_per_iteration.png", "see_per_iteration.png", "trajectories.png", "figures.json"});
  } else {
    folder.Finish();  // the earlier run's figures would no longer match: removed
  }
  if (plot != 0) {
    std::cerr << "uavsec compare: the figures failed (plot_compare.py exit " << plot << "); the data files in "
              << a.out_dir << " are complete\n";
    status = kExitFailed;
  } else if (!a.quiet) {
    std::cout << "wrote the figures in " << a.out_dir << "/: energy_per_iteration.png, see_per_iteration.png,\n"
              << "  trajectories.png, and their data in figures.json\n";
  }
  return status;
}

}  // namespace

Command AddCompareCommand(CLI::App& app) {
  auto a = std::make_shared<CompareArgs>();
  CLI::App* compare = app.add_subcommand("compare", "Run several planners head to head; table, CSV/JSON and the paper's figures");
  // compare shows the robust planner beside the paper's four (it plans for
  // about a minute); montecarlo keeps the four cheap ones by default.
  AddPlannerListOptions(compare, *a, "compare", "proposed,eve-oriented,direct,fixed-antenna,robust");
  AddEvaluationOptions(compare, *a, "Seed of the beam block's Gaussian randomization (default 1)");
  compare->footer(
      "Examples:\n"
      "  uavsec compare                                  # paper scenario, five planners -> compare/ (minutes: robust)\n"
      "  uavsec compare scenarios/urban.yaml --out urban      # the paper's geometry in a city (buildings)\n"
      "  uavsec compare my.yaml --out cmp --planners proposed,direct --option proposed:max_iterations=5\n"
      "  uavsec compare --plugin ./libmine.so --planners proposed,mine --out cmp\n"
      "  uavsec compare --certify --out cmp              # with a proven worst case per planner\n"
      "  tools/plot_compare.py cmp                       # redraw the figures of an existing folder\n"
      "Writes DIR/compare.csv, DIR/compare.json, DIR/<planner>/ (run outputs + iterations.csv) and\n"
      "DIR/{energy_per_iteration,see_per_iteration,trajectories}.png with their data in DIR/figures.json\n"
      "(docs/outputs.md).\n"
      "DIR must be new, empty or an earlier compare output; --force writes into another folder, keeping\n"
      "files no uavsec run wrote. Stale files of the earlier run are removed (docs/outputs.md).\n"
      "Exit status: 0 ok, 1 a planner or the figures failed (the rest is written), 2 bad input.\n");
  return {compare, [a] { return RunCompare(*a); }};
}

}  // namespace uavsec::cli
