#include "tools/cli_common.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <thread>

#include "models/nearest_name.hpp"
#include "planners/registry.hpp"
#include "sim/drivers/planner_factory.hpp"
#include "sim/io/map_io.hpp"
#include "sim/drivers/plugin_loader.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/scenario_settings.hpp"
#include "sim/io/scenario_yaml.hpp"

namespace uavsec::cli {

LoadedScenario LoadScenarioOrBuiltIn(const std::string& path, const std::vector<std::string>& sets) {
  std::vector<ScenarioSetting> settings;
  for (const std::string& item : sets) settings.push_back(ParseScenarioSetting(item));
  const std::string name = path.empty() ? std::string(kBuiltInScenarioName) : path;
  Scenario s = path.empty() ? PaperScenario() : LoadScenarioFile(path);
  if (settings.empty()) return {path.empty() ? MakeWorld(std::move(s)) : LoadWorld(std::move(s)), name};
  s = WithScenarioSettings(std::move(s), settings, name + ": --set");
  return {LoadWorld(std::move(s)), name + " --set " + DescribeSettings(settings)};
}

double MemoryForThisRun() {
  // UAVSEC_MEMORY_BYTES=N: as if this much were available (a share of a
  // machine that others use too; the tests of the limits).
  if (const char* set = std::getenv("UAVSEC_MEMORY_BYTES")) {
    char* end = nullptr;
    const double bytes = std::strtod(set, &end);
    if (end == set || *end != '\0' || !(bytes > 0.0)) {
      throw InputError(std::string("UAVSEC_MEMORY_BYTES=") + set + ": not a number of bytes > 0");
    }
    return bytes;
  }
  // The estimate counts what this process already holds (the program, a
  // built map), so what it holds is added to what is still available.
  return AvailableMemoryBytes() + ResidentBytes();
}

void RequireMemory(const MemoryEstimate& estimate, const MemoryUse& use, const std::string& command) {
  // UAVSEC_SHOW_MEMORY=1: the estimate on stderr (docs/reliability.md; the
  // test that holds it to the measured peak RSS reads it).
  const char* show = std::getenv("UAVSEC_SHOW_MEMORY");
  if (show && std::string(show) == "1") {
    std::fprintf(stderr, "uavsec: %s: memory estimate %.0f bytes: %s\n", command.c_str(), estimate.total_bytes(),
                 estimate.Describe().c_str());
  }
  CheckMemoryFits(estimate, use, command, MemoryForThisRun());
}

void RequireMemory(const World& world, const MemoryUse& use, const std::string& command) {
  RequireMemory(EstimateMemory(world, use), use, command);
}

int ResolvedThreads(int threads) {
  return threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

void AddSetOption(CLI::App* app, std::vector<std::string>& sets) {
  app->add_option("--set", sets,
                  "Change one scenario key, repeatable: its YAML path and a value, e.g. --set jammer.power_w=5 or "
                  "--set eve.nominal_position_m[0]=120 (docs/scenario.md lists the keys)")
      ->option_text("KEY=VALUE");
}

std::vector<std::string> FlagHints(const CLI::App& app, int argc, char** argv) {
  // The deepest subcommand that was selected before the error, and its
  // full name ("uavsec scenario show").
  const CLI::App* cmd = &app;
  for (bool deeper = true; deeper;) {
    deeper = false;
    for (const CLI::App* sub : cmd->get_subcommands()) {
      cmd = sub;
      deeper = true;
      break;
    }
  }
  std::string where;
  for (const CLI::App* a = cmd; a; a = a->get_parent()) where = a->get_name() + (where.empty() ? "" : " " + where);
  // Only its own options: a subcommand does not take its parents'.
  std::vector<std::string> flags;
  for (const CLI::Option* opt : cmd->get_options()) {
    for (const std::string& name : opt->get_lnames()) flags.push_back(name);
  }
  std::vector<std::string> hints;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--") break;
    if (arg.rfind("--", 0) != 0 || arg.size() < 3) continue;
    arg = arg.substr(2, arg.find('=') == std::string::npos ? std::string::npos : arg.find('=') - 2);
    if (std::find(flags.begin(), flags.end(), arg) != flags.end()) continue;
    // A typo, not another word: at most a third of the letters wrong.
    const std::string nearest = NearestName(arg, flags, std::max<std::size_t>(1, arg.size() / 3));
    hints.push_back("--" + arg + " is not an option of " + where +
                    (nearest.empty() ? "; see " + where + " --help" : "; did you mean --" + nearest + "?"));
  }
  return hints;
}

void RequireDistinct(const std::string& output, const std::vector<std::string>& inputs) {
  std::error_code ec;
  for (const std::string& in : inputs) {
    if (!in.empty() && std::filesystem::equivalent(output, in, ec)) {
      throw InputError("output '" + output + "' is the input file '" + in + "'; choose another name");
    }
  }
}

CLI::Validator NonEmptyPath() {
  return CLI::Validator([](std::string& v) { return v.empty() ? std::string("empty path") : std::string(); }, "FILE");
}

PlannerOptions ParseOptions(const std::vector<std::string>& items) {
  PlannerOptions out;
  for (const std::string& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("--option '" + item + "': expected KEY=VALUE");
    if (!out.emplace(item.substr(0, eq), item.substr(eq + 1)).second) {
      throw InputError("--option '" + item.substr(0, eq) + "' given twice");
    }
  }
  return out;
}

int ListPlanners(const std::string& plugin) {
  std::cout << "built-in planners:\n";
  for (const PlannerEntry& e : BuiltInPlanners()) {
    std::printf("  %-16s %s\n", std::string(e.name).c_str(), std::string(e.description).c_str());
  }
  if (!plugin.empty()) {
    const PluginInfo info = InspectPlugin(plugin);
    std::cout << "from " << plugin << ":\n";
    std::printf("  %-16s %s\n", info.name.c_str(), info.description.c_str());
  }
  return kExitOk;
}

void AddPlannerListOptions(CLI::App* app, PlannerListArgs& a, const std::string& default_out,
                           const std::string& default_planners, bool table) {
  a.out_dir = default_out;
  a.planners = default_planners;
  app->add_option("scenario", a.scenario_path, "SCENARIO.yaml (default: built-in paper scenario)");
  app->add_option("--out", a.out_dir, "Output folder (default: " + default_out + ")")->option_text("DIR");
  app->add_option("--planners", a.planners,
                  "Comma-separated planners, built-in or the plugin's (default: " + default_planners + ")")
      ->option_text("A,B,...");
  app->add_option("--option", a.options, "Option for one planner, repeatable")->option_text("PLANNER:KEY=VALUE");
  AddSetOption(app, a.sets);
  app->add_option("--plugin", a.plugin, "Shared library providing a planner named in --planners")->option_text("LIB.so");
  app->add_flag("--no-plots", a.no_plots, "Do not draw the PNG figures (no Python needed)");
  app->add_flag("--quiet", a.quiet, "No progress and no table on the terminal");
  if (table) app->add_flag("--wide", a.wide, "Every column of the terminal table (lines over 100 characters)");
  app->add_flag("--force", a.force,
                "Write into DIR even if it is not empty and not an earlier output of this command (the files of "
                "an earlier uavsec run there are replaced, other files kept)");
}

void AddEvaluationOptions(CLI::App* app, EvaluationArgs& a, const std::string& seed_help) {
  app->add_option("--seed", a.seed, seed_help);
  app->add_flag("--bound-only", a.bound_only, "Skip the worst-case search over the eve disk");
  app->add_flag("--certify", a.certify,
                "Also certify every evaluation's worst case (columns see_certified_bit_per_hz_per_j and "
                "uncertified_slots; seconds per plan in a city)")
      ->excludes("--bound-only");
}

void AddWorkerOptions(CLI::App* app, WorkerArgs& a, const std::string& threads_help, const std::string& unit) {
  app->add_option("--threads", a.threads, threads_help);
  app->add_option("--checkpoint", a.checkpoint, "Resume from / keep finished " + unit + " in FILE")->option_text("FILE");
}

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
    if (name.empty()) throw InputError(command + ": --planners '" + list + "' has an empty name");
    if (find(name) != out.end()) throw InputError(command + ": planner '" + name + "' listed twice in --planners");
    // The name becomes a folder or a column suffix: keep it plain.
    if (name.find('/') != std::string::npos || name.find(',') != std::string::npos || name.front() == '.') {
      throw InputError(command + ": planner name '" + name + "' cannot be a folder name under --out");
    }
    const bool built_in = std::any_of(BuiltInPlanners().begin(), BuiltInPlanners().end(),
                                      [&](const PlannerEntry& e) { return e.name == name; });
    out.push_back({name, {}, built_in ? std::string() : plugin});
    start = comma + 1;
  }
  std::map<std::string, std::vector<std::string>> per_planner;
  for (const std::string& item : option_items) {
    const auto colon = item.find(':');
    if (colon == std::string::npos || colon == 0) {
      throw InputError(command + ": --option '" + item + "': expected PLANNER:KEY=VALUE");
    }
    const std::string name = item.substr(0, colon);
    if (find(name) == out.end()) {
      throw InputError(command + ": --option '" + item + "' names planner '" + name + "', which is not listed");
    }
    per_planner[name].push_back(item.substr(colon + 1));
  }
  for (PlannerRequest& r : out) r.options = ParseOptions(per_planner[r.name]);
  return out;
}

std::unique_ptr<Planner> MakeRequestedPlanner(const PlannerRequest& r, const World& world, std::uint64_t seed) {
  std::unique_ptr<Planner> p = MakePlanner(r.name, r.options, r.plugin, world);
  if (!r.options.count("seed")) p->SetSeed(seed);
  return p;
}

int RunPlotTool(const std::string& command, const std::string& dir) {
  const std::string script = UAVSEC_PLOT_SCRIPT;
  if (!std::filesystem::exists(script)) {
    std::cerr << "uavsec " << command << ": the plotting tool " << script << " is missing; rerun with --no-plots\n";
    return kExitFailed;
  }
  std::string python = "/usr/bin/python3", mpl = "MPLBACKEND=Agg";
  std::vector<char*> argv{python.data(), const_cast<char*>(script.c_str()), const_cast<char*>(dir.c_str()), nullptr};
  std::vector<char*> envp;
  for (char** e = environ; *e; ++e) envp.push_back(*e);
  envp.push_back(mpl.data());
  envp.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), envp.data()) != 0) {
    std::cerr << "uavsec " << command << ": cannot start " << python << " for the figures\n";
    return kExitFailed;
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status)) return kExitFailed;
  return WEXITSTATUS(status);
}

}  // namespace uavsec::cli
