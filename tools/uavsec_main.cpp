// The uavsec command line: parses and dispatches; each command is its own
// file (tools/cmd_<name>.cpp). Exit status: 0 success, 1 internal or solver
// error, 2 bad input (scenario, plan file, flags), 3 the plan violates
// constraints (reported, never scored).

#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sim/io/input_error.hpp"
#include "sim/linked_libraries.hpp"
#include "tools/cli_common.hpp"

int main(int argc, char** argv) {
  using namespace uavsec::cli;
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
      "  uavsec sweep --vary jammer.power_w=0.1:30:log7 --out sweep_pj   # SEE against P_J, four planners\n"
      "  uavsec scenario check my_scenario.yaml\n"
      "Exit status: 0 ok, 1 failed (a solver, a full disk, an output folder it may not write, an internal error),\n"
      "2 bad input (or a run estimated to need more memory than the machine has: refused before any work),\n"
      "3 plan violates constraints.\n");
  // In the order of `uavsec --help`.
  const std::vector<Command> commands = {AddEvalCommand(app),       AddPlanCommand(app),
                                         AddRunCommand(app),        AddCompareCommand(app),
                                         AddMonteCarloCommand(app), AddSweepCommand(app),
                                         AddMapCommand(app),
                                         AddScenarioCommand(app)};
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
    for (const std::string& hint : FlagHints(app, argc, argv)) std::cerr << "uavsec: " << hint << "\n";
    return kExitBadInput;
  }

  try {
    for (const Command& c : commands) {
      if (c.app->parsed()) return c.run();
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
    return kExitFailed;
  } catch (...) {
    std::cerr << "uavsec: error: unknown exception\n";
    return kExitFailed;
  }
  return kExitFailed;
}
