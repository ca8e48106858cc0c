// uavsec montecarlo: the planners' plans scored (or replanned) over the
// eve's true position; the run itself is sim/drivers/monte_carlo_driver.

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/validation.hpp"
#include "sim/drivers/monte_carlo_driver.hpp"
#include "sim/drivers/mpi_world.hpp"
#include "sim/drivers/planner_factory.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/output_folder.hpp"
#include "sim/io/scenario_yaml.hpp"
#include "tools/cli_common.hpp"
#include "tools/report_table.hpp"

namespace uavsec::cli {
namespace {

struct MonteCarloArgs : PlannerListArgs, WorkerArgs {
  std::int64_t samples{1000};
  std::uint64_t seed{1};
  std::string mode{"evaluate"};
  std::string distribution{"uniform"};
  double sigma_m{25.0};
  std::string trials{"csv"};
  CLI::Option* sigma_option{nullptr};  ///< --sigma-m: given on the command line?
};

int RunMonteCarloOn(const MpiWorld& world, const MonteCarloArgs& a) {
  using namespace std::chrono;
  const auto started = steady_clock::now();
  const bool root = world.rank() == 0;
  const LoadedScenario loaded = LoadScenarioOrBuiltIn(a.scenario_path, a.sets);
  MonteCarloJob job;
  job.started = started;
  job.world = &loaded.world;
  job.scenario_source = loaded.source;
  job.checkpoint = a.checkpoint;
  job.out_dir = a.out_dir;
  if (a.trials != "csv" && a.trials != "none") {
    throw InputError("montecarlo: --trials " + a.trials + " (valid: csv, none)");
  }
  job.write_trials_csv = a.trials == "csv";
  MonteCarloOptions& o = job.options;
  if (a.mode == "evaluate") {
    o.mode = MonteCarloOptions::Mode::kEvaluate;
  } else if (a.mode == "replan") {
    o.mode = MonteCarloOptions::Mode::kReplan;
  } else {
    throw InputError("montecarlo: --mode " + a.mode + " (valid: evaluate, replan)");
  }
  if (a.distribution == "uniform") {
    o.distribution.kind = EveDistribution::Kind::kUniform;
  } else if (a.distribution == "gaussian") {
    o.distribution.kind = EveDistribution::Kind::kGaussian;
  } else {
    throw InputError("montecarlo: --distribution " + a.distribution + " (valid: uniform, gaussian)");
  }
  if (a.sigma_option->count() > 0 && o.distribution.kind != EveDistribution::Kind::kGaussian) {
    throw InputError("montecarlo: --sigma-m applies to --distribution gaussian only");
  }
  o.distribution.sigma_m = a.sigma_m;
  o.samples = a.samples;
  o.seed = a.seed;
  o.threads = a.threads;
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("montecarlo: ") + e.what());
  }

  MonteCarloDescription& d = job.description;
  d.scenario_fingerprint = ScenarioFingerprint(loaded.scenario());
  d.mode = a.mode;
  d.seed = a.seed;
  d.distribution = a.distribution == "uniform" ? "uniform" : "gaussian sigma_m=" + FieldChecker::Format(a.sigma_m);
  for (const PlannerRequest& r : ParsePlannerRequests("montecarlo", a.planners, a.options, a.plugin)) {
    // Built once here so that bad options are bad input before any work.
    (void)MakePlanner(r.name, r.options, r.plugin, loaded.world);
    std::string id = r.name;
    for (const auto& [k, v] : r.options) id += " " + k + "=" + v;
    if (!r.plugin.empty()) id += " plugin=" + r.plugin;
    d.planners.push_back(id);
    const World* scenario_world = &loaded.world;
    const std::uint64_t seed = a.seed;
    job.planners.push_back({r.name, [r, scenario_world, seed] { return MakeRequestedPlanner(r, *scenario_world, seed); }});
  }
  {
    // Each planner plans once and keeps its plan, prepared for the trials
    // once and shared by the threads. In replan mode every worker process
    // plans at once. Per process: ranks sharing a machine share its memory.
    const int planners = static_cast<int>(job.planners.size());
    const bool replan = o.mode == MonteCarloOptions::Mode::kReplan;
    RequireMemory(loaded.world,
                  {.runs_at_once = replan ? ResolvedThreads(a.threads) : 1, .plans_kept = planners - 1,
                   .worst_case_searches = 0, .trial_planners = planners},
                  "montecarlo");
  }
  MonteCarloRanks ranks{world.rank(), world.size(),
                        [&world](const std::vector<Trial>& block, int n) { world.SendTrials(block, n); },
                        [&world](int from, int n, bool wait) { return world.ReceiveTrials(from, n, wait); }};
  const bool show = !a.quiet && root && ::isatty(STDERR_FILENO);
  auto run_start = steady_clock::now();
  std::optional<OutputFolder> folder;  // claimed by rank 0 only
  const MonteCarloOutcome out = RunMonteCarloJob(
      job, ranks,
      [&] {
        folder.emplace(OutputFolder::Claim("montecarlo", a.out_dir, a.force));
        run_start = steady_clock::now();
      },
      [&](std::int64_t done, std::int64_t total) {
        if (!show) return;
        const double elapsed = duration<double>(steady_clock::now() - run_start).count();
        const double left = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
        const int width = 30, filled = total > 0 ? static_cast<int>(width * done / total) : width;
        std::fprintf(stderr, "\rmontecarlo [%s%s] %lld/%lld trials, %.0f s left   ", std::string(filled, '#').c_str(),
                     std::string(width - filled, '.').c_str(), static_cast<long long>(done),
                     static_cast<long long>(total), left);
      });
  if (show) std::fprintf(stderr, "\n");
  if (!root) return kExitOk;
  if (!a.quiet) {
    std::cout << "montecarlo on " << loaded.source << ": " << a.samples << " trials, mode " << a.mode << ", seed "
              << a.seed << "\n";
    if (out.resumed_trials) {
      std::cout << out.resumed_trials << " trials resumed from the checkpoint"
                << (world.size() > 1 ? " (rank 0's; each rank resumes its own file)" : "") << "\n";
    }
    PrintMonteCarloTable(std::cout, out.stats, a.wide);
    std::cout << "wrote " << a.out_dir << "/montecarlo.json, " << (job.write_trials_csv ? "trials.csv, " : "")
              << "run-info.json\n";
  }
  int status = kExitOk;
  for (const PlannerStatistics& s : out.stats) {
    if (s.trials == 0) {
      std::cerr << "uavsec montecarlo: planner '" << s.name << "' failed in every trial (its statistics are null)\n";
      status = kExitFailed;
    }
  }
  if (a.no_plots) {
    folder->Finish();  // an earlier run's figure would no longer match the data: removed
    return status;
  }
  const int plot = RunPlotTool("montecarlo", a.out_dir);
  if (plot == 0) {
    folder->Finish({"see_cdf.png", "figures.json"});
  } else {
    folder->Finish();  // the earlier run's figure would no longer match: removed
  }
  if (plot != 0) {
    std::cerr << "uavsec montecarlo: the CDF figure failed (plot_compare.py exit " << plot << "); the data files in "
              << a.out_dir << " are complete\n";
    return kExitFailed;
  }
  if (!a.quiet) std::cout << "wrote " << a.out_dir << "/see_cdf.png and figures.json (its data)\n";
  return status;
}

// Under mpirun: trial i runs on rank i mod R; rank 0 merges every rank's
// blocks and writes. An error on one rank ends every rank (the others would
// wait for its trials).
int RunMonteCarlo(const MonteCarloArgs& a) {
  const MpiWorld world;
  if (world.size() == 1) return RunMonteCarloOn(world, a);
  int code = kExitFailed;
  try {
    return RunMonteCarloOn(world, a);
  } catch (const InputError& e) {
    std::cerr << "uavsec: rank " << world.rank() << ": " << e.what() << "\n";
    code = kExitBadInput;
  } catch (const std::invalid_argument& e) {
    // As main maps it for one rank: a configuration the code cannot serve.
    std::cerr << "uavsec: rank " << world.rank() << ": error: " << e.what() << "\n";
    code = kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "uavsec: rank " << world.rank() << ": error: " << e.what() << "\n";
  }
  world.Abort(code);
}

}  // namespace

Command AddMonteCarloCommand(CLI::App& app) {
  auto a = std::make_shared<MonteCarloArgs>();
  CLI::App* mc = app.add_subcommand("montecarlo", "Monte Carlo over the eve's true position in its disk");
  AddPlannerListOptions(mc, *a, "montecarlo", "proposed,eve-oriented,direct,fixed-antenna");
  mc->add_option("--samples", a->samples, "Number of trials (default 1000)");
  mc->add_option("--mode", a->mode, "evaluate (plan once, score at each draw; default) or replan (plan per trial)");
  mc->add_option("--distribution", a->distribution, "True eve position: uniform over the disk (default) or gaussian");
  a->sigma_option = mc->add_option("--sigma-m", a->sigma_m,
                                   "Standard deviation per axis of the gaussian, truncated to the disk (default 25)");
  mc->add_option("--seed", a->seed, "Seed of every draw (default 1)");
  AddWorkerOptions(mc, *a, "Worker threads (default 0: every core)", "trials");
  mc->add_option("--trials", a->trials,
                 "csv: write every trial to trials.csv (default); none: statistics only (10^7 trials of four "
                 "planners make 2.1 GB of CSV)");
  mc->footer(
      "Examples:\n"
      "  uavsec montecarlo --samples 100000                      # four planners, paper scenario -> montecarlo/\n"
      "  uavsec montecarlo --planners proposed,direct --distribution gaussian --sigma-m 20 --out mc\n"
      "  uavsec montecarlo --mode replan --planners direct --samples 50 --checkpoint mc.ckpt --out mc_replan\n"
      "  uavsec montecarlo --samples 10000000 --trials none --out mc_big   # memory does not grow with --samples\n"
      "Writes DIR/montecarlo.json and DIR/trials.csv (unless --trials none; results only: two runs compare\n"
      "byte for byte),\n"
      "DIR/run-info.json (timings, host, BLAS), DIR/see_cdf.png and its data DIR/figures.json (docs/outputs.md).\n"
      "DIR must be new, empty or an earlier montecarlo output; --force writes into another folder, keeping\n"
      "files no uavsec run wrote. Stale files of the earlier run are removed (docs/outputs.md).\n"
      "Exit status: 0 ok, 1 a planner or the figure failed, 2 bad input.\n");
  return {mc, [a] { return RunMonteCarlo(*a); }};
}

}  // namespace uavsec::cli
