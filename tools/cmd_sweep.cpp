// uavsec sweep: the planners head to head across a parameter range; the run
// itself is sim/drivers/sweep.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "sim/drivers/mpi_world.hpp"
#include "sim/drivers/sweep.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/output_folder.hpp"
#include "sim/io/scenario_settings.hpp"
#include "sim/io/scenario_yaml.hpp"
#include "sim/io/sweep_output.hpp"
#include "tools/cli_common.hpp"

namespace uavsec::cli {
namespace {

struct SweepArgs : PlannerListArgs, EvaluationArgs, WorkerArgs {
  std::vector<std::string> vary;
  std::int64_t mc_samples{0};
  bool keep_runs = false;
};

int RunSweepOn(const MpiWorld& mpi, const SweepArgs& a) {
  using namespace std::chrono;
  const auto started = steady_clock::now();
  const bool root = mpi.rank() == 0;
  const LoadedScenario loaded = LoadScenarioOrBuiltIn(a.scenario_path, a.sets);
  std::vector<SweepAxis> axes;
  for (const std::string& v : a.vary) axes.push_back(ParseSweepAxis(v));
  const std::vector<SweepPoint> points = BuildSweepPoints(loaded.scenario(), axes);

  std::vector<SweepPlanner> planners;
  for (const PlannerRequest& r : ParsePlannerRequests("sweep", a.planners, a.options, a.plugin)) {
    const std::uint64_t seed = a.seed;
    planners.push_back({r.name, r.options, r.plugin, [r, seed](const World& w) { return MakeRequestedPlanner(r, w, seed); }});
  }
  SweepOptions o;
  o.engine.evaluator.worst_case = !a.bound_only;
  o.engine.evaluator.certify = a.certify;
  o.mc_samples = a.mc_samples;
  o.seed = a.seed;
  o.threads = a.threads;
  o.checkpoint = a.checkpoint;
  if (a.keep_runs) o.keep_runs_dir = (std::filesystem::path(a.out_dir) / "runs").string();
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }
  const std::vector<World> worlds = BuildSweepWorlds(points, planners);
  {
    // Every point's world (its map) is held from here on; each worker
    // process runs one point's compare at a time (and its Monte Carlo
    // columns): the largest point's, on every worker at once.
    const int workers = std::min<int>(ResolvedThreads(a.threads), static_cast<int>(points.size()));
    const int n = static_cast<int>(planners.size());
    const MemoryUse use{.runs_at_once = workers, .plans_kept = workers * (n - 1),
                        .worst_case_searches = a.bound_only ? 0 : workers,
                        .trial_planners = a.mc_samples > 0 ? workers * n : 0};
    MemoryEstimate total;
    double largest = -1.0;
    std::string largest_point;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const MemoryEstimate e = EstimateMemory(worlds[i], use);
      total.base_bytes = e.base_bytes;
      total.map_bytes += e.map_bytes;
      const double work = e.total_bytes() - e.base_bytes - e.map_bytes;
      if (work <= largest) continue;
      largest = work;
      largest_point = "point " + std::to_string(points[i].index) + " (" + DescribeSettings(points[i].settings) + ")";
      total.runs_bytes = e.runs_bytes;
      total.kept_bytes = e.kept_bytes;
      total.worst_case_bytes = e.worst_case_bytes;
      total.trials_bytes = e.trials_bytes;
    }
    RequireMemory(total, use, "sweep (all points' maps, and " + largest_point + " on each of " +
                                  std::to_string(workers) + " worker(s))");
  }
  std::optional<OutputFolder> folder;
  const std::string description = SweepDescription(loaded.scenario(), axes, planners, o);

  const bool show = !a.quiet && root && ::isatty(STDERR_FILENO);
  auto run_start = steady_clock::now();
  SweepRanks ranks{mpi.rank(), mpi.size(), [&mpi](const std::string& t) { mpi.SendText(t); },
                   [&mpi](int from) { return mpi.ReceiveText(from); }, [&mpi](bool ok) { return mpi.AllTrue(ok); }};
  std::int64_t resumed = -1;  // the first progress call's count: what the checkpoint held
  const SweepResults results =
      RunSweep(points, worlds, planners, o, description, loaded.source, ranks,
               [&] {
                 // Every input (the checkpoint too) is good: only now touch the disk.
                 folder.emplace(OutputFolder::Claim("sweep", a.out_dir, a.force));
                 run_start = steady_clock::now();
               },
               [&](std::int64_t done, std::int64_t total) {
        if (!show) return;
        if (resumed < 0) resumed = done;
        // The ETA from the points run here: the resumed ones cost nothing.
        const double elapsed = duration<double>(steady_clock::now() - run_start).count();
        const std::int64_t fresh = done - resumed;
        const std::string left =
            fresh > 0 ? std::to_string(static_cast<long long>(elapsed * static_cast<double>(total - done) /
                                                              static_cast<double>(fresh) + 0.5)) + " s left"
                      : "time left after the first point";
        const int width = 30, filled = total > 0 ? static_cast<int>(width * done / total) : width;
        std::fprintf(stderr, "\rsweep [%s%s] %lld/%lld points%s, %s   ", std::string(filled, '#').c_str(),
                     std::string(width - filled, '.').c_str(), static_cast<long long>(done),
                     static_cast<long long>(total), mpi.size() > 1 ? " (rank 0)" : "", left.c_str());
      });
  if (show) std::fprintf(stderr, "\n");
  if (!root) return kExitOk;

  const std::filesystem::path dir(a.out_dir);
  WriteFileAtomically((dir / "sweep.csv").string(), SweepCsv(axes, results.points));
  WriteFileAtomically((dir / "sweep.json").string(), SweepJson(axes, results.points, loaded.source, SweepRunJson(o)));
  WriteFileAtomically((dir / "run-info.json").string(),
                      SweepRunInfo(results.points, duration<double>(steady_clock::now() - started).count(),
                                   results.workers, mpi.size(), results.resumed_points));
  std::vector<std::string> also;
  for (const std::string& f : results.kept_files) {
    also.push_back(std::filesystem::path(f).lexically_relative(dir).string());
  }
  if (!a.quiet) {
    std::cout << "sweep on " << loaded.source << ": " << points.size() << " points x " << planners.size()
              << " planners";
    if (results.resumed_points) std::cout << " (" << results.resumed_points << " points resumed from the checkpoint)";
    std::cout << "\nwrote " << a.out_dir << "/sweep.csv, sweep.json, run-info.json"
              << (a.keep_runs ? " and runs/point<i>/ (each point's compare folder)" : "") << "\n";
  }
  int status = kExitOk;
  if (results.failed_runs > 0) {
    std::cerr << "uavsec sweep: " << results.failed_runs
              << " planner run(s) failed (status 'failed' in sweep.csv, the reason in sweep.json)\n";
    status = kExitFailed;
  }
  if (a.no_plots) {
    folder->Finish(also);
    return status;
  }
  const int plot = RunPlotTool("sweep", a.out_dir);
  if (plot == 0) {
    also.push_back("figures.json");
    for (const SweepAxis& axis : axes) also.push_back(SweepFigureName(axis));
    if (!a.quiet) {
      std::cout << "wrote the figures in " << a.out_dir << "/:";
      for (const SweepAxis& axis : axes) std::cout << " " << SweepFigureName(axis);
      std::cout << " (their data in figures.json)\n";
    }
  } else {
    std::cerr << "uavsec sweep: the figures failed (plot_compare.py exit " << plot << "); the data files in "
              << a.out_dir << " are complete\n";
    status = kExitFailed;
  }
  folder->Finish(also);
  return status;
}

// Under mpirun: point i runs on rank i mod R; rank 0 merges and writes. An
// error on one rank ends every rank (the others would wait for its points).
int RunSweepCommand(const SweepArgs& a) {
  const MpiWorld mpi;
  if (mpi.size() == 1) return RunSweepOn(mpi, a);
  int code = kExitFailed;
  // Each message in one write, so that the ranks' lines do not interleave.
  const std::string rank = "uavsec: rank " + std::to_string(mpi.rank()) + ": ";
  try {
    return RunSweepOn(mpi, a);
  } catch (const SweepInputErrorOnEveryRank& e) {
    std::cerr << (rank + e.what() + "\n") << std::flush;
    return kExitBadInput;  // every rank ends so: nothing to abort
  } catch (const InputError& e) {
    std::cerr << (rank + e.what() + "\n") << std::flush;
    code = kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << (rank + "error: " + e.what() + "\n") << std::flush;
    code = kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << (rank + "error: " + e.what() + "\n") << std::flush;
  }
  mpi.Abort(code);
}

}  // namespace

Command AddSweepCommand(CLI::App& app) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* sweep = app.add_subcommand("sweep", "Run the planners head to head at every point of a parameter range");
  AddPlannerListOptions(sweep, *a, "sweep", "proposed,eve-oriented,direct,fixed-antenna", /*table=*/false);
  sweep->add_option("--vary", a->vary,
                    "A scenario key (or keys moved together) and its values, repeatable (two give a grid): "
                    "KEY=v1,v2,...  KEY=start:stop:step  KEY=start:stop:nCOUNT  KEY=start:stop:logCOUNT  "
                    "KEY1,KEY2=v1,v2 or =(a1,b1),(a2,b2)")
      ->option_text("KEY=LIST")
      ->required();
  sweep->add_option("--mc-samples", a->mc_samples,
                    "Also score each plan at this many true eve positions, as montecarlo does (default 0: none)");
  AddEvaluationOptions(sweep, *a, "Seed of the planners' randomization and of the Monte Carlo draws (default 1)");
  AddWorkerOptions(sweep, *a, "Points run at once, each in its own process (default 0: every core)", "points");
  sweep->add_flag("--keep-runs", a->keep_runs, "Also keep each point's compare folder, DIR/runs/point<i>/");
  sweep->footer(
      "Examples:\n"
      "  uavsec sweep --vary jammer.power_w=0.1:30:log7 --out sweep_pj     # SEE vs P_J, four planners\n"
      "  uavsec sweep --vary eve.radius_m=5,10,20,50,100 --mc-samples 10000 --out sweep_eps\n"
      "  uavsec sweep --vary jammer.nx,jammer.ny=2,4,8 --out sweep_array   # keys moved together\n"
      "  uavsec sweep --vary mission.flight_time_s=30:90:15 --vary jammer.power_w=1,10 --out grid\n"
      "  uavsec sweep --vary 'eve.nominal_position_m[0],eve.nominal_position_m[1]=(120,80),(150,100)' --out eve\n"
      "  uavsec sweep scenarios/urban.yaml --set eve.radius_m=30 --vary jammer.power_w=1:10:n4 --planners proposed,robust\n"
      "  mpirun -np 4 uavsec sweep --vary jammer.power_w=1:30:n12 --checkpoint pj.ckpt --out sweep_pj\n"
      "Every point's scenario is checked before anything runs (all bad points listed, exit 2, nothing\n"
      "written). Range values are rounded to 12 significant digits (0.1:0.5:0.1 gives 0.3, not\n"
      "0.30000000000000004), and the rounded value is what runs. Writes DIR/sweep.csv (one row per point and planner: the varied keys, every\n"
      "compare.csv column but the timings, the ceiling, and the mc_ columns with --mc-samples),\n"
      "DIR/sweep.json, DIR/run-info.json (timings) and one figure per --vary, DIR/sweep_<key>.png, with its\n"
      "data in DIR/figures.json (docs/outputs.md). sweep.csv and sweep.json are the same byte for byte\n"
      "whatever --threads, the MPI ranks or a resume from --checkpoint.\n"
      "Exit status: 0 ok, 1 a planner run or the figures failed (the rest is written), 2 bad input.\n");
  return {sweep, [a] { return RunSweepCommand(*a); }};
}

}  // namespace uavsec::cli
