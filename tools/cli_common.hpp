#pragma once
/// @file
/// What the uavsec commands share (tools/cmd_*.cpp): the exit codes, the
/// scenario argument, the output-folder checks, the planner lists of
/// compare and montecarlo, and the plotting tool.

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "models/scenario.hpp"
#include "models/world.hpp"
#include "planners/planner.hpp"
#include "sim/drivers/memory_estimate.hpp"

namespace uavsec::cli {

constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;      ///< a planner, solver, integrator or internal error
constexpr int kExitBadInput = 2;    ///< a scenario, plan file, flag or option is wrong
constexpr int kExitInvalidPlan = 3;  ///< the plan violates constraints (reported, not scored)

/// One command: its CLI11 subcommand, and what runs when it was given.
struct Command {
  CLI::App* app{nullptr};
  std::function<int()> run;
};

/// The commands, each in its own file (tools/cmd_<name>.cpp).
Command AddEvalCommand(CLI::App& app);
Command AddPlanCommand(CLI::App& app);
Command AddRunCommand(CLI::App& app);
Command AddCompareCommand(CLI::App& app);
Command AddMonteCarloCommand(CLI::App& app);
Command AddSweepCommand(CLI::App& app);
Command AddMapCommand(CLI::App& app);
Command AddScenarioCommand(CLI::App& app);

struct LoadedScenario {
  World world;         ///< the scenario with its map, built once
  std::string source;  ///< the file, or the built-in scenario's name
  const Scenario& scenario() const { return world.scenario(); }
};

/// The world of the file at `path` (its map file read), or of the built-in
/// paper scenario when `path` is empty, with the command's `--set
/// KEY=VALUE` items applied (sim/io/scenario_settings.hpp); the source then
/// records them ("scenarios/paper.yaml --set jammer.power_w=5").
LoadedScenario LoadScenarioOrBuiltIn(const std::string& path, const std::vector<std::string>& sets = {});

/// Before the command's work (the world is built, nothing planned or
/// written): refuses `command` if what it would hold (`use`) is estimated
/// to need more memory than this process can get
/// (sim/drivers/memory_estimate.hpp; MemoryForThisRun), with the estimate.
/// @throws InputError
void RequireMemory(const World& world, const MemoryUse& use, const std::string& command);
void RequireMemory(const MemoryEstimate& estimate, const MemoryUse& use, const std::string& command);
/// The memory a command may use: UAVSEC_MEMORY_BYTES if set, else what is
/// available (AvailableMemoryBytes) plus what this process already holds.
/// @throws InputError if UAVSEC_MEMORY_BYTES is not a positive number
double MemoryForThisRun();
/// The worker count --threads N means (0: every core).
int ResolvedThreads(int threads);

/// `--set KEY=VALUE` (repeatable) on a command that takes a scenario.
void AddSetOption(CLI::App* app, std::vector<std::string>& sets);

/// For a command line CLI11 rejected: "--planner is not an option of
/// uavsec compare; did you mean --planners?" for each unknown --flag, by
/// the options of the (sub)command it was given to.
std::vector<std::string> FlagHints(const CLI::App& app, int argc, char** argv);

/// An output that is also an input would destroy the input: InputError.
void RequireDistinct(const std::string& output, const std::vector<std::string>& inputs);

/// A CLI11 check that a path is not empty.
CLI::Validator NonEmptyPath();

/// --option KEY=VALUE items (each key once).
PlannerOptions ParseOptions(const std::vector<std::string>& items);

/// The built-in planners, and the plugin's with `plugin`.
int ListPlanners(const std::string& plugin);

/// What compare and montecarlo share: a scenario, an output folder and a
/// list of planners with their options.
struct PlannerListArgs {
  std::string scenario_path;
  std::string out_dir;
  std::string planners;  // set by AddPlannerListOptions: each command has its own default
  std::vector<std::string> options;
  std::vector<std::string> sets;  ///< --set KEY=VALUE
  std::string plugin;
  bool no_plots = false;
  bool quiet = false;
  bool wide = false;   ///< every column of the terminal table
  bool force = false;  ///< write into a non-empty folder that is not an earlier output (OutputFolder)
};
/// `table`: the command prints a table (--wide applies).
void AddPlannerListOptions(CLI::App* app, PlannerListArgs& a, const std::string& default_out,
                           const std::string& default_planners, bool table = true);

/// How compare and sweep evaluate each planner: --seed (the planners'
/// randomization), --bound-only, --certify.
struct EvaluationArgs {
  std::uint64_t seed{1};
  bool bound_only = false;
  bool certify = false;
};
void AddEvaluationOptions(CLI::App* app, EvaluationArgs& a, const std::string& seed_help);

/// How montecarlo and sweep spread their work and keep it: --threads and
/// --checkpoint; `unit` names what is kept ("trials", "points").
struct WorkerArgs {
  int threads{0};
  std::string checkpoint;
};
void AddWorkerOptions(CLI::App* app, WorkerArgs& a, const std::string& threads_help, const std::string& unit);

/// One planner of a --planners list, with its --option PLANNER:KEY=VALUE items.
struct PlannerRequest {
  std::string name;
  PlannerOptions options;
  std::string plugin;  ///< empty for a built-in planner
};

/// --planners A,B,... and --option PLANNER:KEY=VALUE of `command` (compare,
/// montecarlo): names unique, non-empty and usable as folder names, every
/// option for a listed planner; names that are not built-in come from `plugin`.
std::vector<PlannerRequest> ParsePlannerRequests(const std::string& command, const std::string& list,
                                                 const std::vector<std::string>& option_items,
                                                 const std::string& plugin);

/// The planner a request names; the command's --seed goes to it
/// (Planner::SetSeed, a plugin's too) unless the request gives its own
/// seed option.
std::unique_ptr<Planner> MakeRequestedPlanner(const PlannerRequest& r, const World& world, std::uint64_t seed);

/// Runs tools/plot_compare.py on the folder (no shell: the folder name is
/// passed as one argument whatever it contains). Returns its exit status;
/// `command` names the caller in messages.
int RunPlotTool(const std::string& command, const std::string& dir);

}  // namespace uavsec::cli
