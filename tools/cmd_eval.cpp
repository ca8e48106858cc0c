// uavsec eval: validate a plan file and score it (bound, worst case, certificate).

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "sim/evaluator.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/plan_csv.hpp"
#include "sim/io/report_json.hpp"
#include "sim/io/scenario_yaml.hpp"
#include "tools/cli_common.hpp"
#include "tools/report_table.hpp"

namespace uavsec::cli {
namespace {

struct EvalArgs {
  std::vector<std::string> files;  // [SCENARIO.yaml] PLAN.csv
  std::string json_path;
  std::vector<std::string> sets;
  bool bound_only = false;
  bool certify = false;
  bool wide = false;
  double gap_bps_per_hz{CertificateOptions{}.gap_bps_per_hz};
  long budget_cells{CertificateOptions{}.max_cells};
};

// The first line that is not blank or a comment.
std::string FirstContentLine(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  for (bool first = true; std::getline(in, line); first = false) {
    if (first && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // a UTF-8 byte-order mark
    if (line.rfind('#', 0) == 0 || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    return line;
  }
  return "";
}

// A plan's header names its columns (docs/outputs.md).
bool LooksLikePlanFile(const std::string& path) {
  const std::string first = FirstContentLine(path);
  return first.find("phi_x") != std::string::npos && first.find(',') != std::string::npos;
}

// A scenario starts with a YAML key.
bool LooksLikeScenarioFile(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".yaml" || ext == ".yml") return true;
  // Else its first line is a top-level key: "name: ..." or "radio:".
  const std::string first = FirstContentLine(path);
  const auto colon = first.find(':');
  return colon != std::string::npos && colon > 0 &&
         first.find_first_not_of("abcdefghijklmnopqrstuvwxyz_") == colon;
}

std::string MadeForAnother(const std::string& plan_path, const PlanOrigin& origin, const LoadedScenario& loaded) {
  return plan_path + " was made for scenario '" + origin.scenario_name + "' (fingerprint " + origin.fingerprint +
         "), not for " + loaded.source + " ('" + loaded.scenario().name + "', fingerprint " +
         ScenarioFingerprint(loaded.scenario()) + "): give that scenario, uavsec eval SCENARIO.yaml " + plan_path;
}

int RunEval(const EvalArgs& a) {
  // Argument-order mistakes, recognized by what the files hold.
  if (a.files.size() == 2 && LooksLikePlanFile(a.files[0])) {
    if (LooksLikePlanFile(a.files[1])) {
      throw InputError("eval: " + a.files[0] + " and " + a.files[1] +
                       " are both plan files; give one scenario and one plan: uavsec eval SCENARIO.yaml PLAN.csv");
    }
    throw InputError("eval: the scenario comes first, then the plan: uavsec eval " + a.files[1] + " " + a.files[0]);
  }
  if (a.files.size() == 1 && !LooksLikePlanFile(a.files[0]) && LooksLikeScenarioFile(a.files[0])) {
    throw InputError("eval: " + a.files[0] + " looks like a scenario; give the plan too: uavsec eval " + a.files[0] +
                     " PLAN.csv");
  }
  const std::string scenario_path = a.files.size() == 2 ? a.files[0] : "";
  const std::string plan_path = a.files.back();
  if (!a.json_path.empty()) RequireDistinct(a.json_path, {scenario_path, plan_path});
  const LoadedScenario loaded = LoadScenarioOrBuiltIn(scenario_path, a.sets);
  const Scenario& s = loaded.scenario();
  // Without a SCENARIO the score is against the built-in one: said first,
  // so that a plan made for another scenario is not scored silently.
  if (scenario_path.empty()) {
    std::cout << "scenario: " << loaded.source << " (none given; for yours: uavsec eval SCENARIO.yaml PLAN.csv)\n";
  }
  // The plan is read whole, then scored slot by slot: as a run's peak.
  RequireMemory(loaded.world, {.runs_at_once = 1, .worst_case_searches = a.bound_only ? 0 : 1}, "eval");
  PlanOrigin origin;
  const Plan plan = [&] {
    try {
      return ReadPlanCsv(plan_path, s.num_ma_elements(), s.mission.num_slots, &origin);
    } catch (const InputError& e) {
      // Read against the wrong scenario, a plan has the wrong size: say so.
      if (origin.fingerprint.empty() || origin.fingerprint == ScenarioFingerprint(s)) throw;
      throw InputError(std::string(e.what()) + "\n" + MadeForAnother(plan_path, origin, loaded));
    }
  }();
  if (!origin.fingerprint.empty() && origin.fingerprint != ScenarioFingerprint(s)) {
    std::cerr << "uavsec eval: warning: " << MadeForAnother(plan_path, origin, loaded) << "\n";
  }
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
  PrintEvaluationTable(std::cout, ev, s, a.wide);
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
  AddSetOption(eval, a->sets);
  eval->add_flag("--wide", a->wide, "Every column of the per-slot table (lines over 100 characters)");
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
