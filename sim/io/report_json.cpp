#include "sim/io/report_json.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "sim/io/atomic_file.hpp"
#include "sim/io/scenario_yaml.hpp"

namespace uavsec {
namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::json ScenarioToJson(const Scenario& scenario) {
  nlohmann::json j = nlohmann::json::object();
  ForEachScenarioKey(scenario, [&j](const char* section, const char* key, const ScenarioValue& value) {
    nlohmann::json& slot = *section ? j[section][key] : j[key];
    std::visit(
        [&slot](const auto& v) {
          if constexpr (std::is_same_v<std::decay_t<decltype(v)>, Eigen::Vector3d>) {
            slot = Vec(v);
          } else {
            slot = v;
          }
        },
        value);
  });
  ForEachObstacleList(scenario, [&j](const char* list, const std::vector<ObstacleFields>& obstacles) {
    nlohmann::json& out = j["environment"][list] = nlohmann::json::array();
    for (const ObstacleFields& fields : obstacles) out.push_back(ObstacleJson(fields));
  });
  return j;
}

nlohmann::json ObstacleJson(const ObstacleFields& fields) {
  nlohmann::json o = nlohmann::json::object();
  for (const auto& [key, value] : fields) {
    if (const double* v = std::get_if<double>(&value)) {
      o[key] = *v;
    } else {
      const Eigen::Vector2d& p = std::get<Eigen::Vector2d>(value);
      o[key] = {p.x(), p.y()};
    }
  }
  return o;
}

nlohmann::json EvaluationToJson(const Evaluation& ev) {
  nlohmann::json j;
  j["valid"] = ev.valid;
  j["violations"] = nlohmann::json::array();
  for (const PlanViolation& v : ev.violations) {
    j["violations"].push_back({{"row", v.row}, {"constraint", v.constraint}, {"detail", v.detail}});
  }
  if (!ev.valid) return j;
  nlohmann::json slots = nlohmann::json::array();
  for (const SlotMetrics& m : ev.slots) {
    slots.push_back({
        {"n", m.n},
        {"t_s", m.t_s},
        {"speed_mps", m.speed_mps},
        {"propulsion_power_w", m.propulsion_power_w},
        {"propulsion_energy_j", m.propulsion_energy_j},
        {"rate_user_bps_per_hz", m.rate_user_bps_per_hz},
        {"rate_eve_bound_bps_per_hz", m.rate_eve_bound_bps_per_hz},
        {"rate_eve_worst_bps_per_hz", m.rate_eve_worst_bps_per_hz},
        {"worst_eve_position_m", {m.worst_eve_position_m.x(), m.worst_eve_position_m.y(), 0.0}},
        {"secrecy_rate_bound_bps_per_hz", m.secrecy_rate_bound_bps_per_hz},
        {"secrecy_rate_worst_bps_per_hz", m.secrecy_rate_worst_bps_per_hz},
        {"dphi_x_rad", m.rotation.dphi_x_rad},
        {"dphi_z_rad", m.rotation.dphi_z_rad},
        {"ma_rotation_time_s", m.rotation.time_s},
        {"ma_power_w", m.rotation.power_w},
        {"ma_energy_j", m.rotation.energy_j},
        {"transmit_energy_j", m.transmit_energy_j},
        {"worst_case_evaluations", m.worst_case_evaluations},
        {"jamming_zeros", m.jamming_zeros},
    });
    if (!std::isnan(m.rate_eve_certified_bps_per_hz)) {  // only with --certify: other files keep their keys
      nlohmann::json& o = slots.back();
      o["rate_eve_certified_bps_per_hz"] = m.rate_eve_certified_bps_per_hz;
      o["secrecy_rate_certified_bps_per_hz"] = m.secrecy_rate_certified_bps_per_hz;
      o["certified"] = m.certified;
      o["certificate_cells"] = m.certificate_cells;
    }
  }
  j["slots"] = std::move(slots);
  const EvaluationTotals& t = ev.totals;
  j["totals"] = {
      {"propulsion_energy_j", t.propulsion_energy_j},
      {"ma_energy_j", t.ma_energy_j},
      {"transmit_energy_j", t.transmit_energy_j},
      {"total_energy_j", t.total_energy_j},
      {"secrecy_bound_bit_per_hz", t.secrecy_bound_bit_per_hz},
      {"secrecy_worst_bit_per_hz", t.secrecy_worst_bit_per_hz},
      {"see_bound_bit_per_hz_per_j", t.see_bound_bit_per_hz_per_j},
      {"see_worst_bit_per_hz_per_j", t.see_worst_bit_per_hz_per_j},
      {"max_worst_minus_bound_bps_per_hz", t.max_worst_minus_bound_bps_per_hz},
      {"max_worst_minus_bound_slot", t.max_worst_minus_bound_slot},
  };
  if (!std::isnan(t.see_certified_bit_per_hz_per_j)) {
    j["totals"]["secrecy_certified_bit_per_hz"] = t.secrecy_certified_bit_per_hz;
    j["totals"]["see_certified_bit_per_hz_per_j"] = t.see_certified_bit_per_hz_per_j;
    j["totals"]["uncertified_slots"] = t.uncertified_slots;
  }
  return j;
}

void WriteEvaluationJson(const std::string& path, const Evaluation& evaluation, const Scenario& scenario,
                         const std::string& scenario_source, const std::string& plan_file) {
  nlohmann::json j = {{"uavsec_version", UAVSEC_VERSION},
                      {"scenario_source", scenario_source},
                      {"plan_file", plan_file},
                      {"scenario", ScenarioToJson(scenario)}};
  j.update(EvaluationToJson(evaluation));
  WriteFileAtomically(path, j.dump(2) + "\n");
}

}  // namespace uavsec
