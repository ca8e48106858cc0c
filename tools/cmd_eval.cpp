// uavsec eval: validate a plan file and score it (bound, worst case, certificate).

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "sim/evaluator.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/plan_csv.hpp"
#include "sim/io/report_json.hpp"
#include "tools/cli_common.hpp"
#include "tools/report_table.hpp"

namespace uavsec::cli {
namespace {

struct EvalArgs {
  std::vector<std::string> files;  // [SCENARIO.yaml] PLAN.csv
  std::string json_path;
  bool bound_only = false;
  bool certify = false;
  double gap_bps_per_hz{CertificateOptions{}.gap_bps_per_hz};
  long budget_cells{CertificateOptions{}.max_cells};
};

int RunEval(const EvalArgs& a) {
  const std::string scenario_path = a.files.size() == 2 ? a.files[0] : "";
  const std::string plan_path = a.files.back();
  if (!a.json_path.empty()) RequireDistinct(a.json_path, {scenario_path, plan_path});
  const LoadedScenario loaded = LoadScenarioOrBuiltIn(scenario_path);
  const Scenario& s = loaded.scenario();
  const Plan plan = ReadPlanCsv(plan_path, s.num_ma_elements(), s.mission.num_slots);
  EvaluatorOptions options;
  options.worst_case = !a.bound_only;
  if (a.certify && a.bound_only) throw InputError("--certify and --bound-only exclude each other");
  options.certify = a.certify;
  options.certificate.gap_bps_per_hz = a.gap_bps_per_hz;
  options.certificate.max_cells = a.budget_cells;
  try {
    options.Validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("uavsec eval: ") + e.what());
  }
  const Evaluator evaluator(loaded.world, options);
  const Evaluation ev = evaluator.Evaluate(plan);
  if (!a.json_path.empty()) WriteEvaluationJson(a.json_path, ev, s, loaded.source, plan_path);
  if (!ev.valid) {
    std::cerr << "uavsec eval: " << plan_path << " is not a valid plan for " << loaded.source << " ("
              << ev.violations.size() << " violated constraint" << (ev.violations.size() == 1 ? "" : "s")
              << "); it is not scored:\n"
              << FormatViolations(ev.violations);
    return kExitInvalidPlan;
  }
  PrintEvaluationTable(std::cout, ev, s);
  if (!a.json_path.empty()) std::cout << "\nwrote " << a.json_path << "\n";
  return kExitOk;
}

}  // namespace

Command AddEvalCommand(CLI::App& app) {
  auto a = std::make_shared<EvalArgs>();
  CLI::App* eval = app.add_subcommand("eval", "Validate a plan file and report secrecy, energy and SEE per slot");
  eval->add_option("files", a->files, "[SCENARIO.yaml] PLAN.csv")->required()->expected(1, 2);
  eval->add_option("--json", a->json_path, "Also write everything as JSON to FILE (atomically)")
      ->option_text("FILE")
      ->check(NonEmptyPath());
  eval->add_flag("--bound-only", a->bound_only, "Skip the worst-case search over the eve disk (bound only)");
  CLI::Option* certify_flag = eval->add_flag("--certify", a->certify,
                 "Also prove an upper bound of each slot's eve rate over the whole disk (branch and bound) and a "
                 "certified lower bound of the worst-case SEE");
  eval->add_option("--certify-gap", a->gap_bps_per_hz,
                   "Certified when the bound is within this of an attained point [bit/s/Hz]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->needs(certify_flag);
  eval->add_option("--certify-budget", a->budget_cells,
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
  return {eval, [a] { return RunEval(*a); }};
}

}  // namespace uavsec::cli
