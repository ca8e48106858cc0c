#include "sim/drivers/compare.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "sim/io/atomic_file.hpp"
#include "sim/io/plan_csv.hpp"
#include "sim/io/report_json.hpp"
#include "sim/io/run_output.hpp"
#include "sim/linked_libraries.hpp"

namespace uavsec {
namespace {

// The scenario's boxes and cylinders, for the trajectory figure's building
// footprints (a loaded map file's voxels are not drawn).
nlohmann::json BuildingsJson(const Scenario& scenario) {
  // in_flight_level: the UAV must fly around it (models/keep_out.hpp's rule).
  const EnvironmentParams& e = scenario.environment;
  const double floor_m = scenario.mission.altitude_m - e.safety_radius_m - e.resolution_m * std::sqrt(3.0) / 2.0;
  nlohmann::json out = nlohmann::json::object();
  ForEachObstacleList(scenario, [&](const char* list, const std::vector<ObstacleFields>& obstacles) {
    nlohmann::json& items = out[list] = nlohmann::json::array();
    for (const ObstacleFields& fields : obstacles) {
      nlohmann::json o = ObstacleJson(fields);
      o["in_flight_level"] = o.at("height_m").get<double>() > floor_m;
      items.push_back(std::move(o));
    }
  });
  return out;
}

double PathLength_m(const Plan& plan) {
  double length = 0.0;
  for (int n = 1; n <= plan.num_slots(); ++n) length += (plan.rows[n].q_m - plan.rows[n - 1].q_m).norm();
  return length;
}

nlohmann::json Number(double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); }

std::array<double, 3> Vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

bool Comparison::all_ok() const {
  for (const ComparedPlanner& p : planners) {
    if (!p.run.ok()) return false;
  }
  return true;
}

Comparison RunComparison(const World& world, std::vector<CompareEntry>& entries, const EngineOptions& options,
                         const std::function<void(const std::string&)>& progress) {
  const Engine engine(world, options);
  Comparison c;
  c.ceiling = ComputeSeeCeiling(SlotScorer(world));
  for (CompareEntry& e : entries) {
    if (progress) progress(e.planner->name());
    ComparedPlanner p;
    p.name = e.planner->name();
    p.options = e.options;
    p.plugin_path = e.plugin_path;
    p.run = engine.Run(*e.planner);
    p.path_length_m = PathLength_m(p.run.commanded);
    c.planners.push_back(std::move(p));
  }
  return c;
}

std::string ComparisonCsv(const Comparison& c) {
  std::string out =
      "planner,status,see_bound_bit_per_hz_per_j,see_worst_bit_per_hz_per_j,fraction_of_ceiling_bound,"
      "fraction_of_ceiling_worst,secrecy_bound_bit_per_hz,secrecy_worst_bit_per_hz,propulsion_energy_j,"
      "ma_energy_j,transmit_energy_j,total_energy_j,path_length_m,flown_see_bound_bit_per_hz_per_j,"
      "flown_see_worst_bit_per_hz_per_j,flown_total_energy_j,ao_iterations,planning_time_s,wall_time_s";
  // The certificate's columns only when it ran (uavsec compare --certify), so
  // that other files keep their layout.
  const bool certified = std::any_of(c.planners.begin(), c.planners.end(), [](const ComparedPlanner& p) {
    return p.run.ok() && !std::isnan(p.run.planned.totals.see_certified_bit_per_hz_per_j);
  });
  out += certified ? ",see_certified_bit_per_hz_per_j,uncertified_slots\n" : "\n";
  const double nan = std::nan("");
  const double ceiling = c.ceiling.see_bit_per_hz_per_j;
  for (const ComparedPlanner& p : c.planners) {
    const bool ok = p.run.ok();
    const EvaluationTotals& t = p.run.planned.totals;
    const EvaluationTotals& f = p.run.flown_eval.totals;
    out += p.name + (ok ? ",ok" : ",failed");
    for (double v : {t.see_bound_bit_per_hz_per_j, t.see_worst_bit_per_hz_per_j, t.see_bound_bit_per_hz_per_j / ceiling,
                     t.see_worst_bit_per_hz_per_j / ceiling, t.secrecy_bound_bit_per_hz, t.secrecy_worst_bit_per_hz,
                     t.propulsion_energy_j, t.ma_energy_j, t.transmit_energy_j, t.total_energy_j}) {
      AppendCsvCell(out, ok ? v : nan);
    }
    AppendCsvCell(out, p.path_length_m);
    for (double v : {f.see_bound_bit_per_hz_per_j, f.see_worst_bit_per_hz_per_j, f.total_energy_j}) AppendCsvCell(out, ok ? v : nan);
    out += ',' + (p.run.iterations.empty() ? std::string() : std::to_string(p.run.iterations.back().iteration));
    AppendCsvCell(out, p.run.planning_time_s);
    AppendCsvCell(out, p.run.wall_time_s);
    if (certified) {
      AppendCsvCell(out, ok ? t.see_certified_bit_per_hz_per_j : nan);
      out += ',' + (ok ? std::to_string(t.uncertified_slots) : std::string());
    }
    out += '\n';
  }
  return out;
}

void WriteComparison(const std::string& dir, const Comparison& c, const Scenario& scenario,
                     const std::string& scenario_source, const EngineOptions& engine) {
  const std::filesystem::path base(dir);
  nlohmann::json planners = nlohmann::json::array();
  for (const ComparedPlanner& p : c.planners) {
    WriteRunOutputs((base / p.name).string(), p.run, scenario,
                    RunDescription{scenario_source, p.name, p.options, p.plugin_path, engine});
    const EvaluationTotals& t = p.run.planned.totals;
    nlohmann::json j = {{"name", p.name},
                        {"dir", p.name},
                        {"status", p.run.ok() ? "ok" : "failed"},
                        {"path_length_m", p.path_length_m},
                        {"planning_time_s", p.run.planning_time_s},
                        {"wall_time_s", p.run.wall_time_s},
                        // null for a planner that does not iterate (an empty cell in compare.csv)
                        {"ao_iterations", p.run.iterations.empty() ? nlohmann::json(nullptr)
                                                                   : nlohmann::json(p.run.iterations.back().iteration)}};
    if (!p.run.ok()) {
      j["failure"] = ToString(p.run.status);
      j["error"] = p.run.error;
    } else {
      j["see_bound_bit_per_hz_per_j"] = t.see_bound_bit_per_hz_per_j;
      j["see_worst_bit_per_hz_per_j"] = Number(t.see_worst_bit_per_hz_per_j);
      j["fraction_of_ceiling_bound"] = t.see_bound_bit_per_hz_per_j / c.ceiling.see_bit_per_hz_per_j;
      j["fraction_of_ceiling_worst"] = Number(t.see_worst_bit_per_hz_per_j / c.ceiling.see_bit_per_hz_per_j);
      j["secrecy_bound_bit_per_hz"] = t.secrecy_bound_bit_per_hz;
      j["secrecy_worst_bit_per_hz"] = Number(t.secrecy_worst_bit_per_hz);
      if (!std::isnan(t.see_certified_bit_per_hz_per_j)) {  // uavsec compare --certify
        j["see_certified_bit_per_hz_per_j"] = t.see_certified_bit_per_hz_per_j;
        j["uncertified_slots"] = t.uncertified_slots;
      }
      j["energy_j"] = {{"propulsion", t.propulsion_energy_j},
                       {"ma", t.ma_energy_j},
                       {"transmit", t.transmit_energy_j},
                       {"total", t.total_energy_j}};
      const EvaluationTotals& f = p.run.flown_eval.totals;
      j["flown"] = {{"see_bound_bit_per_hz_per_j", f.see_bound_bit_per_hz_per_j},
                    {"see_worst_bit_per_hz_per_j", Number(f.see_worst_bit_per_hz_per_j)},
                    {"total_energy_j", f.total_energy_j}};
    }
    planners.push_back(std::move(j));
  }
  nlohmann::json root = {
      {"uavsec_version", UAVSEC_VERSION},
      {"linear_algebra", LinearAlgebraJson()},
      {"scenario", scenario_source},
      {"worst_case", engine.evaluator.worst_case},
      {"ceiling_bit_per_hz_per_j", c.ceiling.see_bit_per_hz_per_j},
      {"ceiling",
       {{"rate_user_max_bps_per_hz", c.ceiling.rate_user_max_bps_per_hz},
        {"min_propulsion_power_w", c.ceiling.min_power_w},
        {"min_power_speed_mps", c.ceiling.min_power_speed_mps}}},
      {"nodes",
       {{"base_station_m", Vec3(scenario.base_station.position_m)},
        {"user_m", Vec3(scenario.user.position_m)},
        {"eve_nominal_m", Vec3(scenario.eve.nominal_position_m)},
        {"eve_radius_m", scenario.eve.radius_m},
        {"start_m", Vec3(scenario.mission.start_m)},
        {"end_m", Vec3(scenario.mission.end_m)}}},
      {"buildings", BuildingsJson(scenario)},
      {"planners", planners}};
  WriteFileAtomically((base / "compare.csv").string(), ComparisonCsv(c));
  WriteFileAtomically((base / "compare.json").string(), root.dump(2) + "\n");
}

}  // namespace uavsec
