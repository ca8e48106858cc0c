// uavsec run: plan with one planner, fly it through the rotor dynamics, score it.

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "sim/drivers/planner_factory.hpp"
#include "sim/engine.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/run_output.hpp"
#include "sim/io/output_folder.hpp"
#include "tools/cli_common.hpp"

namespace uavsec::cli {
namespace {

struct RunArgs {
  std::string scenario_path;
  std::string planner;
  std::vector<std::string> options;
  std::vector<std::string> sets;
  std::string plugin;
  std::string out_dir;
  bool quiet = false;
  bool list = false;
  bool from_hover = false;
  bool bound_only = false;
  bool force = false;
};

int RunMission(const RunArgs& a) {
  if (a.list) return ListPlanners(a.plugin);
  if (a.planner.empty()) throw InputError("run: --planner NAME is required (see uavsec run --list)");
  if (a.out_dir.empty()) throw InputError("run: --out DIR is required");
  const LoadedScenario loaded = LoadScenarioOrBuiltIn(a.scenario_path, a.sets);
  const PlannerOptions options = ParseOptions(a.options);
  // The planner first: a bad name or option must not leave a folder behind.
  const std::unique_ptr<Planner> planner = MakePlanner(a.planner, options, a.plugin, loaded.world);
  RequireMemory(loaded.world, {.runs_at_once = 1, .worst_case_searches = a.bound_only ? 0 : 1},
                "run");
  // Make sure the outputs can be written before flying the mission.
  const OutputFolder folder = OutputFolder::Claim("run", a.out_dir, a.force);
  EngineOptions engine_options;
  engine_options.start_at_first_slot_velocity = !a.from_hover;
  engine_options.evaluator.worst_case = !a.bound_only;
  const Engine engine(loaded.world, engine_options);
  const bool show_progress = !a.quiet && ::isatty(STDERR_FILENO);
  const RunResult result = engine.Run(*planner, [&](int n, int total) {
    if (show_progress) std::fprintf(stderr, "\r%s: slot %d/%d", a.planner.c_str(), n, total);
  });
  if (show_progress) std::fprintf(stderr, "\n");
  RunDescription d{loaded.source, a.planner, options, a.plugin, engine_options};
  WriteRunOutputs(a.out_dir, result, loaded.scenario(), d);
  folder.Finish();  // e.g. an earlier AO run's iterations.csv, which this run has not
  if (!result.ok()) {
    std::cerr << "uavsec run: " << result.error << "\n"
              << "uavsec run: kept the " << result.completed_slots << " completed slots in " << a.out_dir << "/\n";
    return kExitFailed;
  }
  if (!a.quiet) {
    const auto& p = result.planned.totals;
    const auto& f = result.flown_eval.totals;
    std::printf("planner %s on %s\n", a.planner.c_str(), loaded.source.c_str());
    std::printf("wrote %s/: plan.csv, flown.csv, slots.csv, summary.json\n", a.out_dir.c_str());
    std::printf("              planned (slot model)   flown (integrated)\n");
    std::printf("energy J      %18.3f   %18.3f\n", p.total_energy_j, f.total_energy_j);
    std::printf("SEE bound     %18.6e   %18.6e   bit/Hz/J\n", p.see_bound_bit_per_hz_per_j, f.see_bound_bit_per_hz_per_j);
    std::printf("SEE worst     %18.6e   %18.6e   bit/Hz/J\n", p.see_worst_bit_per_hz_per_j, f.see_worst_bit_per_hz_per_j);
    std::printf("(SEE worst: worst case (per slot), the eve at the worst point of its disk in every slot)\n");
    const double end_error = (result.flown.rows.back().q_m - loaded.scenario().mission.end_m).norm();
    std::printf("max deviation of the flown path: %.4f m; end error %.4f m; wall time %.3f s\n",
                result.max_deviation_m, end_error, result.wall_time_s);
  }
  for (const PlanViolation& v : result.flown_eval.violations) {
    std::fprintf(stderr, "uavsec run: warning: slot %d: %s\n", v.row, v.detail.c_str());
  }
  if (!result.reached_end) {
    std::fprintf(stderr, "uavsec run: warning: the flown path ends %.3f m from q_F (more than %.3g m): the dynamics "
                 "could not follow the commands; the flown figures cover a shorter mission\n",
                 (result.flown.rows.back().q_m - loaded.scenario().mission.end_m).norm(), kEndToleranceM);
  }
  return kExitOk;
}

}  // namespace

Command AddRunCommand(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand("run", "Fly a planner's mission through the rotor dynamics and score it");
  run->add_option("scenario", a->scenario_path, "SCENARIO.yaml (default: built-in paper scenario)");
  run->add_option("--planner", a->planner, "Planner name (see --list)")->option_text("NAME");
  run->add_option("--option", a->options,
                  "Planner option, repeatable (docs/planners.md; e.g. straight: beam=zero|eve, proposed: init=PLAN.csv)")
      ->option_text("KEY=VALUE");
  AddSetOption(run, a->sets);
  run->add_option("--plugin", a->plugin, "Load a planner from this shared library (docs/planners.md)")
      ->option_text("LIB.so");
  run->add_option("--out", a->out_dir, "Output folder: plan.csv, flown.csv, slots.csv, summary.json")
      ->option_text("DIR");
  run->add_flag("--list", a->list, "List the planners (built-in, and the plugin's with --plugin)");
  run->add_flag("--quiet", a->quiet, "No progress line and no summary on the terminal");
  run->add_flag("--from-hover", a->from_hover, "Start from hover instead of at the first slot's commanded velocity");
  run->add_flag("--bound-only", a->bound_only, "Skip the worst-case search over the eve disk");
  run->add_flag("--force", a->force,
                "Write into DIR even if it is not empty and not an earlier run output (the files of an earlier "
                "uavsec run there are replaced, other files kept)");
  run->footer(
      "Examples:\n"
      "  uavsec run --planner proposed --out runs/proposed\n"
      "  uavsec run --planner proposed --option max_iterations=5 --option init=my_plan.csv --out runs/p5\n"
      "  uavsec run scenarios/paper.yaml --planner straight --option beam=eve --out runs/straight_eve\n"
      "  uavsec run --plugin ./libmine.so --planner mine --out runs/mine\n"
      "  uavsec run --list\n"
      "DIR must be new, empty or an earlier run output; --force writes into another folder, keeping\n"
      "files no uavsec run wrote. Stale files of the earlier run are removed (docs/outputs.md).\n"
      "Exit status: 0 ok, 1 the planner or the integrator failed (completed slots kept), 2 bad input.\n");
  return {run, [a] { return RunMission(*a); }};
}

}  // namespace uavsec::cli
