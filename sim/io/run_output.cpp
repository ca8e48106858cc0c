#include "sim/io/run_output.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include <nlohmann/json.hpp>

#include "sim/io/atomic_file.hpp"
#include "sim/io/plan_csv.hpp"
#include "sim/io/report_json.hpp"
#include "sim/linked_libraries.hpp"

namespace uavsec {
namespace {

nlohmann::json Totals(const Evaluation& ev) { return EvaluationToJson(ev)["totals"]; }

}  // namespace

std::string SlotsCsv(const RunResult& r, double dt) {
  std::string out =
      "n,t_s,speed_planned_mps,speed_flown_mps,propulsion_energy_planned_j,propulsion_energy_flown_j,"
      "max_deviation_m,rate_user_bps_per_hz,rate_user_flown_bps_per_hz,rate_eve_bound_bps_per_hz,"
      "rate_eve_bound_flown_bps_per_hz,rate_eve_worst_bps_per_hz,rate_eve_worst_flown_bps_per_hz,"
      "secrecy_rate_bound_bps_per_hz,secrecy_rate_worst_bps_per_hz,ma_energy_j,transmit_energy_j\n";
  const double nan = std::nan("");
  for (int n = 1; n <= r.completed_slots; ++n) {
    const FlownSlot& f = r.slots[n - 1];
    const bool scored = r.ok();
    const SlotMetrics* p = scored ? &r.planned.slots[n - 1] : nullptr;
    const SlotMetrics* q = scored ? &r.flown_eval.slots[n - 1] : nullptr;
    out += std::to_string(n);
    AppendCsvCell(out, n * dt);
    AppendCsvCell(out, (r.commanded.rows[n].q_m - r.commanded.rows[n - 1].q_m).norm() / dt);
    AppendCsvCell(out, (r.flown.rows[n].q_m - r.flown.rows[n - 1].q_m).norm() / dt);
    AppendCsvCell(out, p ? p->propulsion_energy_j : nan);
    AppendCsvCell(out, f.propulsion_energy_j);
    AppendCsvCell(out, f.max_deviation_m);
    for (auto field : {&SlotMetrics::rate_user_bps_per_hz, &SlotMetrics::rate_eve_bound_bps_per_hz,
                       &SlotMetrics::rate_eve_worst_bps_per_hz}) {
      AppendCsvCell(out, p ? p->*field : nan);
      AppendCsvCell(out, q ? q->*field : nan);
    }
    AppendCsvCell(out, p ? p->secrecy_rate_bound_bps_per_hz : nan);
    AppendCsvCell(out, p ? p->secrecy_rate_worst_bps_per_hz : nan);
    AppendCsvCell(out, p ? p->rotation.energy_j : nan);
    AppendCsvCell(out, p ? p->transmit_energy_j : nan);
    out += '\n';
  }
  return out;
}

// One row per AO iteration: what the compare figures plot (docs/outputs.md).
std::string IterationsCsv(const RunResult& r) {
  std::string out =
      "iteration,see_bound_bit_per_hz_per_j,see_worst_bit_per_hz_per_j,secrecy_bound_bit_per_hz,"
      "propulsion_energy_j,ma_energy_j,transmit_energy_j,total_energy_j,trajectory_time_s,angle_time_s,"
      "beam_time_s,trajectory_solves,angle_steps,beam_sdp_solves,beam_rank_one,beam_randomized,"
      "trajectory_status,angle_status,beam_status\n";
  auto text = [](const std::string& s) {
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  for (std::size_t i = 0; i < r.iterations.size(); ++i) {
    const PlannerIteration& it = r.iterations[i];
    out += std::to_string(it.iteration);
    for (double v : {it.see_bound_bit_per_hz_per_j, r.iteration_see_worst_bit_per_hz_per_j[i],
                     it.secrecy_bound_bit_per_hz, it.propulsion_energy_j, it.ma_energy_j, it.transmit_energy_j,
                     it.total_energy_j, it.trajectory_time_s, it.angle_time_s, it.beam_time_s}) {
      AppendCsvCell(out, v);
    }
    for (int v : {it.trajectory_solves, it.angle_steps, it.beam_sdp_solves, it.beam_rank_one, it.beam_randomized}) {
      out += "," + std::to_string(v);
    }
    out += "," + text(it.trajectory_status.ToString()) + "," + text(it.angle_status.ToString()) + "," +
           text(it.beam_status.ToString()) + "\n";
  }
  return out;
}

nlohmann::json RunSummaryJson(const RunResult& r, const Scenario& scenario, const RunDescription& d) {
  nlohmann::json j;
  j["uavsec_version"] = UAVSEC_VERSION;
  j["linear_algebra"] = LinearAlgebraJson();
  j["status"] = r.ok() ? "ok" : "failed";
  if (!r.ok()) {
    j["failure"] = ToString(r.status);  // what kind (RunStatus); "error" says what happened
    j["error"] = r.error;
    j["failed_slot"] = r.failed_slot;
  }
  j["completed_slots"] = r.completed_slots;
  j["planner"] = {{"name", d.planner_name}, {"options", d.planner_options}, {"plugin", d.plugin_path}};
  j["engine"] = {{"start_at_first_slot_velocity", d.engine.start_at_first_slot_velocity},
                 {"deviation_samples_per_slot", d.engine.deviation_samples_per_slot},
                 {"worst_case", d.engine.evaluator.worst_case}};
  j["scenario_source"] = d.scenario_source;
  j["scenario"] = ScenarioToJson(scenario);
  j["wall_time_s"] = r.wall_time_s;
  j["planning_time_s"] = r.planning_time_s;
  j["integrator"] = {{"method", "ARKODE ERKStep (SUNDIALS 6.4)"},
                     {"steps", r.integrator_steps},
                     {"rhs_evals", r.integrator_rhs_evals}};
  j["max_deviation_m"] = r.max_deviation_m;
  if (!r.iterations.empty()) {
    const PlannerIteration& last = r.iterations.back();
    j["iterations"] = {{"count", last.iteration}, {"file", "iterations.csv"}};
  }
  j["max_thrust_n"] = r.max_thrust_n;
  if (r.ok()) {
    j["planned"] = Totals(r.planned);
    j["flown"] = Totals(r.flown_eval);
    j["flown"]["end_error_m"] = (r.flown.rows.back().q_m - scenario.mission.end_m).norm();
    j["flown"]["reached_end"] = r.reached_end;
    nlohmann::json collisions = nlohmann::json::array();
    for (const PlanViolation& v : r.flown_eval.violations) {
      collisions.push_back({{"constraint", v.constraint}, {"slot", v.row}, {"detail", v.detail}});
    }
    j["flown"]["violations"] = collisions;
    double level = 0.0;
    for (const FlownSlot& f : r.slots) level += f.propulsion_energy_level_j;
    j["flown"]["propulsion_energy_level_j"] = level;
  }
  return j;
}

void WriteRunOutputs(const std::string& dir, const RunResult& r, const Scenario& scenario,
                     const RunDescription& d) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create output folder '" + dir + "': " + ec.message());
  const std::filesystem::path base(dir);
  const PlanOrigin origin = PlanOriginOf(scenario);
  WriteFileAtomically((base / "plan.csv").string(), FormatPlanCsv(r.commanded, &origin));
  WriteFileAtomically((base / "flown.csv").string(), FormatPlanCsv(r.flown, &origin));
  WriteFileAtomically((base / "slots.csv").string(), SlotsCsv(r, scenario.dt_s()));
  if (!r.iterations.empty()) WriteFileAtomically((base / "iterations.csv").string(), IterationsCsv(r));
  WriteFileAtomically((base / "summary.json").string(), RunSummaryJson(r, scenario, d).dump(2) + "\n");
}

}  // namespace uavsec
