// The uavsec command line. Exit status: 0 success, 1 internal or solver
// error, 2 bad input (scenario, plan file, flags), 3 the plan violates
// constraints (reported, never scored).

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <map>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "models/scenario.hpp"
#include "planners/ao_planner.hpp"
#include "planners/direct_path.hpp"
#include "planners/registry.hpp"
#include "sim/atomic_file.hpp"
#include "sim/compare.hpp"
#include "sim/linked_libraries.hpp"
#include "sim/monte_carlo.hpp"
#include "sim/monte_carlo_output.hpp"
#include "sim/mpi_world.hpp"
#include "sim/engine.hpp"
#include "sim/plugin_loader.hpp"
#include "sim/run_output.hpp"
#include "sim/evaluator.hpp"
#include "sim/input_error.hpp"
#include "sim/map_io.hpp"
#include "sim/plan_csv.hpp"
#include "sim/planner_factory.hpp"
#include "sim/report_json.hpp"
#include "sim/scenario_yaml.hpp"
#include "tools/report_table.hpp"

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitInvalidPlan = 3;

struct LoadedScenario {
  uavsec::Scenario scenario;
  std::string source;
};

// An output that is also an input would destroy the input: refuse.
void RequireDistinct(const std::string& output, const std::vector<std::string>& inputs) {
  std::error_code ec;
  for (const std::string& in : inputs) {
    if (!in.empty() && std::filesystem::equivalent(output, in, ec)) {
      throw uavsec::InputError("output '" + output + "' is the input file '" + in + "'; choose another name");
    }
  }
}

LoadedScenario LoadScenarioOrBuiltIn(const std::string& path) {
  if (path.empty()) return {uavsec::PaperScenario(), uavsec::kBuiltInScenarioName};
  return {uavsec::LoadScenarioFile(path), path};
}

struct CertifyArgs {
  bool on{false};
  double gap_bps_per_hz{uavsec::CertificateOptions{}.gap_bps_per_hz};
  long budget_cells{uavsec::CertificateOptions{}.max_cells};
};

int RunEval(const std::vector<std::string>& files, const std::string& json_path, bool bound_only,
            const CertifyArgs& certify) {
  const std::string scenario_path = files.size() == 2 ? files[0] : "";
  const std::string plan_path = files.back();
  if (!json_path.empty()) RequireDistinct(json_path, {scenario_path, plan_path});
  const LoadedScenario loaded = LoadScenarioOrBuiltIn(scenario_path);
  const uavsec::Scenario& s = loaded.scenario;
  const uavsec::Plan plan = uavsec::ReadPlanCsv(plan_path, s.num_ma_elements(), s.mission.num_slots);
  uavsec::EvaluatorOptions options;
  options.worst_case = !bound_only;
  if (certify.on && bound_only) throw uavsec::InputError("--certify and --bound-only exclude each other");
  options.certify = certify.on;
  options.certificate.gap_bps_per_hz = certify.gap_bps_per_hz;
  options.certificate.max_cells = certify.budget_cells;
  try {
    options.Validate();
  } catch (const std::invalid_argument& e) {
    throw uavsec::InputError(std::string("uavsec eval: ") + e.what());
  }
  const uavsec::Evaluator evaluator(s, options);
  const uavsec::Evaluation ev = evaluator.Evaluate(plan);
  if (!json_path.empty()) uavsec::WriteEvaluationJson(json_path, ev, s, loaded.source, plan_path);
  if (!ev.valid) {
    std::cerr << "uavsec eval: " << plan_path << " is not a valid plan for " << loaded.source << " ("
              << ev.violations.size() << " violated constraint" << (ev.violations.size() == 1 ? "" : "s")
              << "); it is not scored:\n"
              << uavsec::FormatViolations(ev.violations);
    return kExitInvalidPlan;
  }
  uavsec::PrintEvaluationTable(std::cout, ev, s);
  if (!json_path.empty()) std::cout << "\nwrote " << json_path << "\n";
  return 0;
}

int RunPlanStraight(const std::string& scenario_path, const std::string& out_path) {
  RequireDistinct(out_path, {scenario_path});
  const LoadedScenario loaded = LoadScenarioOrBuiltIn(scenario_path);
  uavsec::WritePlanCsv(out_path, uavsec::DirectPathPlan(loaded.scenario));
  std::cout << "wrote " << out_path << " (straight line, " << loaded.scenario.mission.num_slots << " slots, "
            << loaded.source << ")\n";
  return 0;
}

struct RunArgs {
  std::string scenario_path;
  std::string planner;
  std::vector<std::string> options;
  std::string plugin;
  std::string out_dir;
  bool quiet = false;
  bool list = false;
  bool from_hover = false;
  bool bound_only = false;
};

uavsec::PlannerOptions ParseOptions(const std::vector<std::string>& items) {
  uavsec::PlannerOptions out;
  for (const std::string& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw uavsec::InputError("--option '" + item + "': expected KEY=VALUE");
    }
    if (!out.emplace(item.substr(0, eq), item.substr(eq + 1)).second) {
      throw uavsec::InputError("--option '" + item.substr(0, eq) + "' given twice");
    }
  }
  return out;
}

int ListPlanners(const std::string& plugin) {
  std::cout << "built-in planners:\n";
  for (const uavsec::PlannerEntry& e : uavsec::BuiltInPlanners()) {
    std::printf("  %-16s %s\n", std::string(e.name).c_str(), std::string(e.description).c_str());
  }
  if (!plugin.empty()) {
    const uavsec::PluginInfo info = uavsec::InspectPlugin(plugin);
    std::cout << "from " << plugin << ":\n";
    std::printf("  %-16s %s\n", info.name.c_str(), info.description.c_str());
  }
  return 0;
}

// Creates `dir` if needed and proves it writable, before hours of work go into it.
void RequireWritableFolder(const std::string& command, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw uavsec::InputError(command + ": cannot use '" + dir + "' as the output folder" +
                             (ec ? ": " + ec.message() : ": it is not a folder"));
  }
  uavsec::WriteFileAtomically((std::filesystem::path(dir) / ".uavsec_write_test").string(), "");
  std::filesystem::remove(std::filesystem::path(dir) / ".uavsec_write_test", ec);
}

int RunMission(const RunArgs& a) {
  if (a.list) return ListPlanners(a.plugin);
  if (a.planner.empty()) throw uavsec::InputError("run: --planner NAME is required (see uavsec run --list)");
  if (a.out_dir.empty()) throw uavsec::InputError("run: --out DIR is required");
  const LoadedScenario loaded = LoadScenarioOrBuiltIn(a.scenario_path);
  const uavsec::PlannerOptions options = ParseOptions(a.options);
  // The planner first: a bad name or option must not leave a folder behind.
  const std::unique_ptr<uavsec::Planner> planner = uavsec::MakePlanner(a.planner, options, a.plugin, loaded.scenario);
  // Make sure the outputs can be written before flying the mission.
  RequireWritableFolder("run", a.out_dir);
  uavsec::EngineOptions engine_options;
  engine_options.start_at_first_slot_velocity = !a.from_hover;
  engine_options.evaluator.worst_case = !a.bound_only;
  const uavsec::Engine engine(loaded.scenario, engine_options);
  const bool show_progress = !a.quiet && ::isatty(STDERR_FILENO);
  const uavsec::RunResult result = engine.Run(*planner, [&](int n, int total) {
    if (show_progress) std::fprintf(stderr, "\r%s: slot %d/%d", a.planner.c_str(), n, total);
  });
  if (show_progress) std::fprintf(stderr, "\n");
  uavsec::RunDescription d{loaded.source, a.planner, options, a.plugin, engine_options};
  uavsec::WriteRunOutputs(a.out_dir, result, loaded.scenario, d);
  if (!result.ok) {
    std::cerr << "uavsec run: " << result.error << "\n"
              << "uavsec run: kept the " << result.completed_slots << " completed slots in " << a.out_dir << "/\n";
    return 1;
  }
  if (!a.quiet) {
    const auto& p = result.planned.totals;
    const auto& f = result.flown_eval.totals;
    std::printf("planner %s on %s: wrote %s/{plan,flown,slots}.csv and summary.json\n", a.planner.c_str(),
                loaded.source.c_str(), a.out_dir.c_str());
    std::printf("              planned (slot model)   flown (integrated)\n");
    std::printf("energy J      %18.3f   %18.3f\n", p.total_energy_j, f.total_energy_j);
    std::printf("SEE bound     %18.6e   %18.6e   bit/Hz/J\n", p.see_bound_bit_per_hz_per_j, f.see_bound_bit_per_hz_per_j);
    std::printf("SEE worst     %18.6e   %18.6e   bit/Hz/J\n", p.see_worst_bit_per_hz_per_j, f.see_worst_bit_per_hz_per_j);
    const double end_error = (result.flown.rows.back().q_m - loaded.scenario.mission.end_m).norm();
    std::printf("max deviation of the flown path: %.4f m; end error %.4f m; wall time %.3f s\n",
                result.max_deviation_m, end_error, result.wall_time_s);
  }
  for (const uavsec::PlanViolation& v : result.flown_eval.violations) {
    std::fprintf(stderr, "uavsec run: warning: slot %d: %s\n", v.row, v.detail.c_str());
  }
  if (!result.reached_end) {
    std::fprintf(stderr, "uavsec run: warning: the flown path ends %.3f m from q_F (more than %.3g m): the dynamics "
                 "could not follow the commands; the flown figures cover a shorter mission\n",
                 (result.flown.rows.back().q_m - loaded.scenario.mission.end_m).norm(), uavsec::kEndToleranceM);
  }
  return 0;
}

// What compare and montecarlo share: a scenario, an output folder and a
// list of planners with their options.
struct PlannerListArgs {
  std::string scenario_path;
  std::string out_dir;
  std::string planners;  // set by AddPlannerListOptions: each command has its own default
  std::vector<std::string> options;
  std::string plugin;
  bool no_plots = false;
  bool quiet = false;
};

void AddPlannerListOptions(CLI::App* app, PlannerListArgs& a, const std::string& default_out,
                           const std::string& default_planners) {
  a.out_dir = default_out;
  a.planners = default_planners;
  app->add_option("scenario", a.scenario_path, "SCENARIO.yaml (default: built-in paper scenario)");
  app->add_option("--out", a.out_dir, "Output folder (default: " + default_out + ")")->option_text("DIR");
  app->add_option("--planners", a.planners,
                  "Comma-separated planners, built-in or the plugin's (default: " + default_planners + ")")
      ->option_text("A,B,...");
  app->add_option("--option", a.options, "Option for one planner, repeatable")->option_text("PLANNER:KEY=VALUE");
  app->add_option("--plugin", a.plugin, "Shared library providing a planner named in --planners")->option_text("LIB.so");
  app->add_flag("--no-plots", a.no_plots, "Do not draw the PNG figures (no Python needed)");
  app->add_flag("--quiet", a.quiet, "No progress and no table on the terminal");
}

struct CompareArgs : PlannerListArgs {
  std::uint64_t seed{1};
  bool bound_only = false;
  bool certify = false;
};

// With --no-plots, figures left in DIR by an earlier run would no longer
// match its data files: remove them.
void RemoveStaleFigures(const std::string& dir, std::initializer_list<const char*> names) {
  std::error_code ec;
  for (const char* n : names) std::filesystem::remove(std::filesystem::path(dir) / n, ec);
}

// Runs tools/plot_compare.py on the folder (no shell: the folder name is
// passed as one argument whatever it contains). Returns its exit status.
int RunPlotTool(const std::string& dir) {
  const std::string script = UAVSEC_PLOT_SCRIPT;
  if (!std::filesystem::exists(script)) {
    std::cerr << "uavsec compare: the plotting tool " << script << " is missing; rerun with --no-plots\n";
    return 1;
  }
  std::string python = "/usr/bin/python3", mpl = "MPLBACKEND=Agg";
  std::vector<char*> argv{python.data(), const_cast<char*>(script.c_str()), const_cast<char*>(dir.c_str()), nullptr};
  std::vector<char*> envp;
  for (char** e = environ; *e; ++e) envp.push_back(*e);
  envp.push_back(mpl.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), envp.data()) != 0) {
    std::cerr << "uavsec compare: cannot start " << python << " for the figures\n";
    return 1;
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status)) return 1;
  return WEXITSTATUS(status);
}

// One planner of a --planners list, with its --option PLANNER:KEY=VALUE items.
struct PlannerRequest {
  std::string name;
  uavsec::PlannerOptions options;
  std::string plugin;  ///< empty for a built-in planner
};

// --planners A,B,... and --option PLANNER:KEY=VALUE of `command` (compare,
// montecarlo): names unique, non-empty and usable as folder names, every
// option for a listed planner; names that are not built-in come from `plugin`.
std::vector<PlannerRequest> ParsePlannerRequests(const std::string& command, const std::string& list,
                                                 const std::vector<std::string>& option_items,
                                                 const std::string& plugin) {
  std::vector<PlannerRequest> out;
  auto find = [&](const std::string& name) {
    return std::find_if(out.begin(), out.end(), [&](const PlannerRequest& r) { return r.name == name; });
  };
  for (std::size_t start = 0; start <= list.size();) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string name = list.substr(start, comma - start);
    if (name.empty()) throw uavsec::InputError(command + ": --planners '" + list + "' has an empty name");
    if (find(name) != out.end()) throw uavsec::InputError(command + ": planner '" + name + "' listed twice in --planners");
    // The name becomes a folder or a column suffix: keep it plain.
    if (name.find('/') != std::string::npos || name.find(',') != std::string::npos || name.front() == '.') {
      throw uavsec::InputError(command + ": planner name '" + name + "' cannot be a folder name under --out");
    }
    const bool built_in = std::any_of(uavsec::BuiltInPlanners().begin(), uavsec::BuiltInPlanners().end(),
                                      [&](const uavsec::PlannerEntry& e) { return e.name == name; });
    out.push_back({name, {}, built_in ? std::string() : plugin});
    start = comma + 1;
  }
  std::map<std::string, std::vector<std::string>> per_planner;
  for (const std::string& item : option_items) {
    const auto colon = item.find(':');
    if (colon == std::string::npos || colon == 0) {
      throw uavsec::InputError(command + ": --option '" + item + "': expected PLANNER:KEY=VALUE");
    }
    const std::string name = item.substr(0, colon);
    if (find(name) == out.end()) {
      throw uavsec::InputError(command + ": --option '" + item + "' names planner '" + name + "', which is not listed");
    }
    per_planner[name].push_back(item.substr(colon + 1));
  }
  for (PlannerRequest& r : out) r.options = ParseOptions(per_planner[r.name]);
  return out;
}

// The planner a request names; the command's --seed goes to an AO planner's
// Gaussian randomization unless the request gives its own seed option.
std::unique_ptr<uavsec::Planner> MakeRequestedPlanner(const PlannerRequest& r, const uavsec::Scenario& scenario,
                                                      std::uint64_t seed) {
  std::unique_ptr<uavsec::Planner> p = uavsec::MakePlanner(r.name, r.options, r.plugin, scenario);
  if (auto* ao = dynamic_cast<uavsec::AoPlanner*>(p.get()); ao && !r.options.count("seed")) ao->SetSeed(seed);
  return p;
}

int RunCompare(const CompareArgs& a) {
  const LoadedScenario loaded = LoadScenarioOrBuiltIn(a.scenario_path);
  std::vector<uavsec::CompareEntry> entries;
  for (const PlannerRequest& r : ParsePlannerRequests("compare", a.planners, a.options, a.plugin)) {
    std::unique_ptr<uavsec::Planner> planner = MakeRequestedPlanner(r, loaded.scenario, a.seed);
    entries.push_back({std::move(planner), r.options, r.plugin});
  }
  // Only now, with every planner built and every option accepted, touch the disk.
  RequireWritableFolder("compare", a.out_dir);
  uavsec::EngineOptions engine_options;
  engine_options.evaluator.worst_case = !a.bound_only;
  engine_options.evaluator.certify = a.certify;
  const bool show_progress = !a.quiet && ::isatty(STDERR_FILENO);
  const uavsec::Comparison c = uavsec::RunComparison(loaded.scenario, entries, engine_options, [&](const std::string& n) {
    if (show_progress) std::fprintf(stderr, "compare: running %s ...\n", n.c_str());
  });
  uavsec::WriteComparison(a.out_dir, c, loaded.scenario, loaded.source, engine_options);
  if (!a.quiet) {
    std::cout << "compare on " << loaded.source << " (seed " << a.seed << "):\n";
    uavsec::PrintComparisonTable(std::cout, c);
    std::cout << "wrote " << a.out_dir << "/compare.csv, compare.json and one folder per planner\n";
  }
  int status = c.all_ok() ? 0 : 1;
  if (!c.all_ok()) std::cerr << "uavsec compare: at least one planner failed (see the table and compare.json)\n";
  if (a.no_plots) {
    RemoveStaleFigures(a.out_dir, {"energy_per_iteration.png", "see_per_iteration.png", "trajectories.png", "figures.json"});
  }
  if (!a.no_plots) {
    const int plot = RunPlotTool(a.out_dir);
    if (plot != 0) {
      std::cerr << "uavsec compare: the figures failed (plot_compare.py exit " << plot << "); the data files in "
                << a.out_dir << " are complete\n";
      status = 1;
    } else if (!a.quiet) {
      std::cout << "wrote " << a.out_dir
                << "/{energy_per_iteration,see_per_iteration,trajectories}.png and figures.json (their data)\n";
    }
  }
  return status;
}

struct MonteCarloArgs : PlannerListArgs {
  std::int64_t samples{1000};
  std::uint64_t seed{1};
  std::string mode{"evaluate"};
  std::string distribution{"uniform"};
  double sigma_m{25.0};
  int threads{0};
  std::string checkpoint;
  bool sigma_given = false;  ///< --sigma-m on the command line
};

void PrintMonteCarloTable(const std::vector<uavsec::PlannerStatistics>& stats) {
  std::printf("%-14s %12s %25s %11s %11s %11s %8s %8s %8s %7s %7s %11s %11s\n", "planner", "mean SEE", "95% CI",
              "p5 SEE", "p50 SEE", "p95 SEE", "p5 sec", "p50 sec", "p95 sec", "out/slt", "out/msn", "worst SEE",
              "bound SEE");
  for (const uavsec::PlannerStatistics& s : stats) {
    std::printf("%-14s %12.5e [%11.5e,%11.5e] %11.5e %11.5e %11.5e %8.2f %8.2f %8.2f %7.4f %7.4f %11.5e %11.5e\n",
                s.name.c_str(), s.mean_see, s.ci95_low_see, s.ci95_high_see, s.p5_see, s.p50_see, s.p95_see,
                s.p5_secrecy, s.p50_secrecy, s.p95_secrecy, s.outage_slot_probability, s.outage_mission_probability,
                s.worst_see, s.bound_see);
    if (s.failed_trials > 0) std::printf("  %s failed in %lld trials\n", s.name.c_str(), static_cast<long long>(s.failed_trials));
  }
  std::printf("SEE in bit/Hz/J, secrecy (sec) in bit/Hz; out/slt, out/msn: secrecy outage probability per slot and "
              "over the mission; bound SEE: the plan's SEE by the paper's bound\n");
}

int RunMonteCarloOn(const uavsec::MpiWorld& world, const MonteCarloArgs& a);

// Under mpirun: trial i runs on rank i mod R; rank 0 gathers and writes. An
// error on one rank ends every rank (the others would wait in the gather).
int RunMonteCarlo(const MonteCarloArgs& a) {
  const uavsec::MpiWorld world;
  if (world.size() == 1) return RunMonteCarloOn(world, a);
  int code = 1;
  try {
    return RunMonteCarloOn(world, a);
  } catch (const uavsec::InputError& e) {
    std::cerr << "uavsec: rank " << world.rank() << ": " << e.what() << "\n";
    code = kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "uavsec: rank " << world.rank() << ": error: " << e.what() << "\n";
  }
  world.Abort(code);
}

int RunMonteCarloOn(const uavsec::MpiWorld& world, const MonteCarloArgs& a) {
  using namespace std::chrono;
  const auto wall_start = steady_clock::now();
  const bool root = world.rank() == 0;
  const LoadedScenario loaded = LoadScenarioOrBuiltIn(a.scenario_path);
  uavsec::MonteCarloOptions o;
  if (a.mode == "evaluate") {
    o.mode = uavsec::MonteCarloOptions::Mode::kEvaluate;
  } else if (a.mode == "replan") {
    o.mode = uavsec::MonteCarloOptions::Mode::kReplan;
  } else {
    throw uavsec::InputError("montecarlo: --mode " + a.mode + " (valid: evaluate, replan)");
  }
  if (a.distribution == "uniform") {
    o.distribution.kind = uavsec::EveDistribution::Kind::kUniform;
  } else if (a.distribution == "gaussian") {
    o.distribution.kind = uavsec::EveDistribution::Kind::kGaussian;
  } else {
    throw uavsec::InputError("montecarlo: --distribution " + a.distribution + " (valid: uniform, gaussian)");
  }
  if (a.sigma_given && o.distribution.kind != uavsec::EveDistribution::Kind::kGaussian) {
    throw uavsec::InputError("montecarlo: --sigma-m applies to --distribution gaussian only");
  }
  o.distribution.sigma_m = a.sigma_m;
  o.samples = a.samples;
  o.seed = a.seed;
  o.threads = a.threads;
  try {
    o.Validate();
  } catch (const std::invalid_argument& e) {
    throw uavsec::InputError(std::string("montecarlo: ") + e.what());
  }

  uavsec::MonteCarloDescription d;
  d.scenario_yaml = uavsec::ScenarioToYaml(loaded.scenario);
  d.mode = a.mode;
  d.seed = a.seed;
  d.distribution = a.distribution == "uniform" ? "uniform" : "gaussian sigma_m=" + uavsec::FieldChecker::Format(a.sigma_m);
  std::vector<uavsec::MonteCarloPlanner> planners;
  std::vector<std::string> names;
  for (const PlannerRequest& r : ParsePlannerRequests("montecarlo", a.planners, a.options, a.plugin)) {
    // Built once here so that bad options are bad input before any work.
    (void)uavsec::MakePlanner(r.name, r.options, r.plugin, loaded.scenario);
    std::string id = r.name;
    for (const auto& [k, v] : r.options) id += " " + k + "=" + v;
    if (!r.plugin.empty()) id += " plugin=" + r.plugin;
    d.planners.push_back(id);
    names.push_back(r.name);
    const uavsec::Scenario* scenario = &loaded.scenario;
    const std::uint64_t seed = a.seed;
    planners.push_back({r.name, [r, scenario, seed] { return MakeRequestedPlanner(r, *scenario, seed); }});
  }
  // Each rank keeps its own checkpoint (its own share of the trials).
  const std::string checkpoint =
      a.checkpoint.empty() || world.size() == 1
          ? a.checkpoint
          : a.checkpoint + ".rank" + std::to_string(world.rank()) + "of" + std::to_string(world.size());
  const auto owns = [&](std::int64_t i) { return i % world.size() == world.rank(); };
  std::vector<uavsec::Trial> trials;
  if (!checkpoint.empty()) {
    for (uavsec::Trial& t : uavsec::ReadCheckpoint(checkpoint, d)) {
      if (t.index < a.samples && owns(t.index)) trials.push_back(std::move(t));
    }
  }
  if (root) RequireWritableFolder("montecarlo", a.out_dir);
  std::vector<std::int64_t> skip;
  for (const uavsec::Trial& t : trials) skip.push_back(t.index);
  std::sort(skip.begin(), skip.end());
  const std::size_t resumed = trials.size();

  // Checkpoint: every finished trial, rewritten atomically at most every
  // two seconds (and at the end), so a kill loses at most that much work.
  auto last_flush = steady_clock::now();
  auto flush = [&] {
    if (checkpoint.empty()) return;
    std::vector<uavsec::Trial> sorted = trials;
    std::sort(sorted.begin(), sorted.end(), [](const auto& x, const auto& y) { return x.index < y.index; });
    uavsec::WriteCheckpoint(checkpoint, d, sorted);
    last_flush = steady_clock::now();
  };
  const bool show = !a.quiet && root && ::isatty(STDERR_FILENO);
  const auto run_start = steady_clock::now();
  std::vector<double> bound_see;
  uavsec::RunTrials(
      loaded.scenario, planners, o, skip, owns,
      [&](const std::vector<uavsec::Trial>& batch) {
        trials.insert(trials.end(), batch.begin(), batch.end());
        if (steady_clock::now() - last_flush > seconds(2)) flush();
      },
      [&](std::int64_t done, std::int64_t total) {
        if (!show) return;
        const double elapsed = duration<double>(steady_clock::now() - run_start).count();
        const double left = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
        const int width = 30, filled = total > 0 ? static_cast<int>(width * done / total) : width;
        std::fprintf(stderr, "\rmontecarlo [%s%s] %lld/%lld trials, %.0f s left   ", std::string(filled, '#').c_str(),
                     std::string(width - filled, '.').c_str(), static_cast<long long>(done),
                     static_cast<long long>(total), left);
      },
      &bound_see);
  if (show) std::fprintf(stderr, "\n");
  flush();
  trials = world.GatherTrials(trials, static_cast<int>(planners.size()));
  if (!root) return 0;
  std::sort(trials.begin(), trials.end(), [](const auto& x, const auto& y) { return x.index < y.index; });

  const int num_slots = loaded.scenario.mission.num_slots;
  std::vector<uavsec::PlannerStatistics> stats = uavsec::Summarize(names, trials, num_slots);
  for (std::size_t k = 0; k < stats.size(); ++k) stats[k].bound_see = k < bound_see.size() ? bound_see[k] : std::nan("");
  const std::filesystem::path dir(a.out_dir);
  const bool replan = o.mode == uavsec::MonteCarloOptions::Mode::kReplan;
  uavsec::WriteFileAtomically((dir / "trials.csv").string(), uavsec::TrialsCsv(names, trials, replan));
  uavsec::WriteFileAtomically((dir / "montecarlo.json").string(),
                              uavsec::MonteCarloJson(d, loaded.source, a.samples, stats, num_slots));
  char host[256] = "";
  ::gethostname(host, sizeof host - 1);
  const nlohmann::json info = {
      {"wall_time_s", duration<double>(steady_clock::now() - wall_start).count()},
      {"threads", a.threads > 0 ? a.threads : static_cast<int>(std::thread::hardware_concurrency())},
      {"mpi_ranks", world.size()},
      {"host", host},
      {"resumed_trials", resumed},
      {"uavsec_version", UAVSEC_VERSION},
      {"linear_algebra", uavsec::LinearAlgebraJson()}};
  uavsec::WriteFileAtomically((dir / "run-info.json").string(), info.dump(2) + "\n");
  if (!a.quiet) {
    std::cout << "montecarlo on " << loaded.source << ": " << a.samples << " trials, mode " << a.mode << ", seed "
              << a.seed << (resumed ? ", " + std::to_string(resumed) + " resumed from the checkpoint" : "") << "\n";
    PrintMonteCarloTable(stats);
    std::cout << "wrote " << a.out_dir << "/montecarlo.json, trials.csv, run-info.json\n";
  }
  int status = 0;
  for (const uavsec::PlannerStatistics& s : stats) {
    if (s.trials == 0) {
      std::cerr << "uavsec montecarlo: planner '" << s.name << "' failed in every trial (its statistics are null)\n";
      status = 1;
    }
  }
  if (a.no_plots) RemoveStaleFigures(a.out_dir, {"see_cdf.png", "figures.json"});
  if (!a.no_plots) {
    const int plot = RunPlotTool(a.out_dir);
    if (plot != 0) {
      std::cerr << "uavsec montecarlo: the CDF figure failed (plot_compare.py exit " << plot << "); the data files in "
                << a.out_dir << " are complete\n";
      return 1;
    }
    if (!a.quiet) std::cout << "wrote " << a.out_dir << "/see_cdf.png and figures.json (its data)\n";
  }
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"uavsec: secure UAV communications with a movable-antenna friendly jammer.\n"
               "Scenario files are YAML (docs/scenario.md); with no SCENARIO the built-in paper scenario\n"
               "(scenarios/paper.yaml, the paper's Table I) is used.",
               "uavsec"};
  // With the BLAS and LAPACK files actually loaded: they decide the last
  // digits of every solver result (docs/performance.md, "BLAS and rounding").
  app.set_version_flag("--version", [] {
    const uavsec::LinearAlgebraLibraries libs = uavsec::LoadedLinearAlgebraLibraries();
    return std::string("uavsec ") + UAVSEC_VERSION + "\nBLAS:   " + (libs.blas.empty() ? "(not loaded)" : libs.blas) +
           "\nLAPACK: " + (libs.lapack.empty() ? "(not loaded)" : libs.lapack);
  });
  app.require_subcommand(1);
  app.footer(
      "Examples:\n"
      "  uavsec compare                             # the five planners on the paper scenario -> compare/\n"
      "  uavsec run --planner proposed --out runs/proposed   # one planner, flown through the dynamics\n"
      "  uavsec plan straight --out straight.csv    # straight-line plan on the paper scenario\n"
      "  uavsec eval straight.csv                   # score a plan file: secrecy, energy, SEE\n"
      "  uavsec eval scenarios/paper.yaml my.csv --json my.json\n"
      "  uavsec scenario check my_scenario.yaml\n"
      "Exit status: 0 ok, 1 internal error, 2 bad input, 3 plan violates constraints.\n");

  std::vector<std::string> eval_files;
  std::string json_path;
  bool bound_only = false;
  CLI::App* eval = app.add_subcommand("eval", "Validate a plan file and report secrecy, energy and SEE per slot");
  eval->add_option("files", eval_files, "[SCENARIO.yaml] PLAN.csv")->required()->expected(1, 2);
  eval->add_option("--json", json_path, "Also write everything as JSON to FILE (atomically)")
      ->option_text("FILE")
      ->check(CLI::Validator([](std::string& v) { return v.empty() ? std::string("empty path") : std::string(); },
                             "FILE"));
  eval->add_flag("--bound-only", bound_only, "Skip the worst-case search over the eve disk (bound only)");
  CertifyArgs certify_args;
  CLI::Option* certify_flag = eval->add_flag("--certify", certify_args.on,
                 "Also prove an upper bound of each slot's eve rate over the whole disk (branch and bound) and a "
                 "certified lower bound of the worst-case SEE");
  eval->add_option("--certify-gap", certify_args.gap_bps_per_hz,
                   "Certified when the bound is within this of an attained point [bit/s/Hz]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->needs(certify_flag);
  eval->add_option("--certify-budget", certify_args.budget_cells,
                   "Work budget: cells bounded per slot; past it the slot is flagged")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->needs(certify_flag);
  eval->footer(
      "Examples:\n"
      "  uavsec eval plan.csv                         # built-in paper scenario\n"
      "  uavsec eval scenarios/paper.yaml plan.csv --json report.json\n"
      "  uavsec eval plan.csv --certify               # a proven worst case per slot\n"
      "Plan CSV: header n,t,x,y,z,phi_x,phi_y,phi_z,w0_re,w0_im,... rows n = 0..N (docs/outputs.md).\n");

  CLI::App* plan = app.add_subcommand("plan", "Write a plan file from a built-in planner");
  plan->require_subcommand(1);
  std::string plan_scenario, plan_out;
  CLI::App* straight = plan->add_subcommand("straight", "Straight line q_I -> q_F at constant speed, angles fixed, no jamming");
  straight->add_option("scenario", plan_scenario, "SCENARIO.yaml (default: built-in paper scenario)");
  straight->add_option("--out", plan_out, "Plan CSV to write")
      ->required()
      ->option_text("FILE")
      ->check(CLI::Validator([](std::string& v) { return v.empty() ? std::string("empty path") : std::string(); },
                             "FILE"));
  straight->footer("Example:\n  uavsec plan straight --out straight.csv && uavsec eval straight.csv\n");

  RunArgs run_args;
  CLI::App* run = app.add_subcommand("run", "Fly a planner's mission through the rotor dynamics and score it");
  run->add_option("scenario", run_args.scenario_path, "SCENARIO.yaml (default: built-in paper scenario)");
  run->add_option("--planner", run_args.planner, "Planner name (see --list)")->option_text("NAME");
  run->add_option("--option", run_args.options,
                  "Planner option, repeatable (docs/planners.md; e.g. straight: beam=zero|eve, proposed: init=PLAN.csv)")
      ->option_text("KEY=VALUE");
  run->add_option("--plugin", run_args.plugin, "Load a planner from this shared library (docs/planners.md)")
      ->option_text("LIB.so");
  run->add_option("--out", run_args.out_dir, "Output folder: plan.csv, flown.csv, slots.csv, summary.json")
      ->option_text("DIR");
  run->add_flag("--list", run_args.list, "List the planners (built-in, and the plugin's with --plugin)");
  run->add_flag("--quiet", run_args.quiet, "No progress line and no summary on the terminal");
  run->add_flag("--from-hover", run_args.from_hover,
                "Start from hover instead of at the first slot's commanded velocity");
  run->add_flag("--bound-only", run_args.bound_only, "Skip the worst-case search over the eve disk");
  run->footer(
      "Examples:\n"
      "  uavsec run --planner proposed --out runs/proposed\n"
      "  uavsec run --planner proposed --option max_iterations=5 --option init=my_plan.csv --out runs/p5\n"
      "  uavsec run scenarios/paper.yaml --planner straight --option beam=eve --out runs/straight_eve\n"
      "  uavsec run --plugin ./libmine.so --planner mine --out runs/mine\n"
      "  uavsec run --list\n"
      "Exit status: 0 ok, 1 the planner or the integrator failed (completed slots kept), 2 bad input.\n");

  CompareArgs compare_args;
  CLI::App* compare = app.add_subcommand("compare", "Run several planners head to head; table, CSV/JSON and the paper's figures");
  // compare shows the robust planner beside the paper's four (it plans for
  // about a minute); montecarlo keeps the four cheap ones by default.
  AddPlannerListOptions(compare, compare_args, "compare", "proposed,eve-oriented,direct,fixed-antenna,robust");
  compare->add_option("--seed", compare_args.seed, "Seed of the beam block's Gaussian randomization (default 1)");
  compare->add_flag("--bound-only", compare_args.bound_only, "Skip the worst-case search over the eve disk");
  compare->add_flag("--certify", compare_args.certify,
                    "Also certify every evaluation's worst case (columns see_certified_bit_per_hz_per_j and "
                    "uncertified_slots; seconds per plan in a city)")
      ->excludes("--bound-only");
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
      "Exit status: 0 ok, 1 a planner or the figures failed (the rest is written), 2 bad input.\n");

  MonteCarloArgs mc_args;
  CLI::App* mc = app.add_subcommand("montecarlo", "Monte Carlo over the eve's true position in its disk");
  AddPlannerListOptions(mc, mc_args, "montecarlo", "proposed,eve-oriented,direct,fixed-antenna");
  mc->add_option("--samples", mc_args.samples, "Number of trials (default 1000)");
  mc->add_option("--mode", mc_args.mode, "evaluate (plan once, score at each draw; default) or replan (plan per trial)");
  mc->add_option("--distribution", mc_args.distribution, "True eve position: uniform over the disk (default) or gaussian");
  CLI::Option* sigma_option = mc->add_option("--sigma-m", mc_args.sigma_m, "Standard deviation per axis of the gaussian, truncated to the disk (default 25)");
  mc->add_option("--seed", mc_args.seed, "Seed of every draw (default 1)");
  mc->add_option("--threads", mc_args.threads, "Worker threads (default 0: every core)");
  mc->add_option("--checkpoint", mc_args.checkpoint, "Resume from / keep finished trials in FILE")->option_text("FILE");
  mc->footer(
      "Examples:\n"
      "  uavsec montecarlo --samples 100000                      # four planners, paper scenario -> montecarlo/\n"
      "  uavsec montecarlo --planners proposed,direct --distribution gaussian --sigma-m 20 --out mc\n"
      "  uavsec montecarlo --mode replan --planners direct --samples 50 --checkpoint mc.ckpt --out mc_replan\n"
      "Writes DIR/montecarlo.json and DIR/trials.csv (results only: two runs compare byte for byte),\n"
      "DIR/run-info.json (timings, host, BLAS), DIR/see_cdf.png and its data DIR/figures.json (docs/outputs.md).\n"
      "Exit status: 0 ok, 1 a planner or the figure failed, 2 bad input.\n");

  std::string map_scenario, map_out;
  CLI::App* map = app.add_subcommand("map", "Build the scenario's environment and write it as an OctoMap file");
  map->add_option("scenario", map_scenario, "SCENARIO.yaml (default: built-in paper scenario, which has no buildings)");
  map->add_option("--out", map_out, "OctoMap binary tree to write (.bt)")->required()->option_text("FILE.bt");
  map->footer(
      "Example:\n  uavsec map scenarios/urban.yaml --out city.bt && octovis city.bt\n"
      "Buildings come from environment.boxes / environment.cylinders and environment.map_file (docs/scenario.md).\n");

  CLI::App* scen = app.add_subcommand("scenario", "Check or print a scenario");
  scen->require_subcommand(1);
  std::string show_path, check_path;
  CLI::App* show = scen->add_subcommand("show", "Print the scenario as resolved (every key, defaults filled in)");
  show->add_option("scenario", show_path, "SCENARIO.yaml (default: built-in paper scenario)");
  show->footer("Example:\n  uavsec scenario show > my.yaml    # a complete file to edit\n");
  CLI::App* check = scen->add_subcommand("check", "Validate a scenario file; exit 2 with every problem listed");
  check->add_option("scenario", check_path, "SCENARIO.yaml")->required();
  check->footer("Example:\n  uavsec scenario check scenarios/paper.yaml\n");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  }

  try {
    if (*eval) return RunEval(eval_files, json_path, bound_only, certify_args);
    if (*straight) return RunPlanStraight(plan_scenario, plan_out);
    if (*compare) return RunCompare(compare_args);
    if (*map) {
      if (std::filesystem::path(map_out).extension() != ".bt") {
        throw uavsec::InputError("map: --out " + map_out + ": the file must end in .bt (OctoMap binary tree)");
      }
      const LoadedScenario loaded = LoadScenarioOrBuiltIn(map_scenario);
      const std::unique_ptr<uavsec::Environment> env = uavsec::BuildEnvironment(loaded.scenario);
      uavsec::WriteMapFile(map_out, *env);
      std::cout << "wrote " << map_out << ": " << env->occupied_voxels() << " occupied voxels of "
                << loaded.scenario.environment.resolution_m << " m (" << loaded.source << ")\n";
      return 0;
    }
    if (*mc) {
      mc_args.sigma_given = sigma_option->count() > 0;
      return RunMonteCarlo(mc_args);
    }
    if (*run) return RunMission(run_args);
    if (*show) {
      std::cout << uavsec::ScenarioToYaml(LoadScenarioOrBuiltIn(show_path).scenario);
      return 0;
    }
    if (*check) {
      const uavsec::Scenario s = uavsec::LoadScenarioFile(check_path);
      std::cout << check_path << ": ok (scenario '" << s.name << "')\n";
      return 0;
    }
  } catch (const uavsec::InputError& e) {
    std::cerr << "uavsec: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    // A configuration the code cannot serve (an eve disk too large for the
    // worst-case grid, say): the message says what and what to do.
    std::cerr << "uavsec: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "uavsec: error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cerr << "uavsec: error: unknown exception\n";
    return 1;
  }
  return 1;
}
