// Over 500 lines: the schema tables (flat keys and obstacle lists), the strict
// reader that reports by file and line, and the writers that must match it
// share the tables' private types; split, those would move into a header.
#include "sim/io/scenario_yaml.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "sim/io/input_error.hpp"
#include "sim/io/map_io.hpp"

namespace uavsec {
namespace {

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// How a key's value is read into the scenario.
enum class Kind { kNumber, kInteger, kVector3, kString };

struct Key {
  const char* name;
  Kind kind;
  bool required;
  std::function<void*(Scenario&)> field;  // address of the target member
};

struct Section {
  const char* name;  // "" for top-level scalar keys
  std::vector<Key> keys;
};

template <typename T>
std::function<void*(Scenario&)> Field(T Scenario::*member) {
  return [member](Scenario& s) -> void* { return &(s.*member); };
}
template <typename Group, typename T>
std::function<void*(Scenario&)> Field(Group Scenario::*group, T Group::*member) {
  return [group, member](Scenario& s) -> void* { return &((s.*group).*member); };
}

const std::vector<Section>& Schema() {
  static const std::vector<Section> schema = {
      {"", {{"name", Kind::kString, false, Field(&Scenario::name)}}},
      {"radio",
       {{"frequency_hz", Kind::kNumber, true, Field(&Scenario::radio, &RadioParams::frequency_hz)},
        {"noise_user_dbm", Kind::kNumber, true, Field(&Scenario::radio, &RadioParams::noise_user_dbm)},
        {"noise_eve_dbm", Kind::kNumber, true, Field(&Scenario::radio, &RadioParams::noise_eve_dbm)}}},
      {"base_station",
       {{"position_m", Kind::kVector3, true, Field(&Scenario::base_station, &BaseStationParams::position_m)},
        {"num_antennas", Kind::kInteger, true, Field(&Scenario::base_station, &BaseStationParams::num_antennas)},
        {"power_w", Kind::kNumber, true, Field(&Scenario::base_station, &BaseStationParams::power_w)}}},
      {"jammer",
       {{"nx", Kind::kInteger, true, Field(&Scenario::jammer, &JammerParams::nx)},
        {"ny", Kind::kInteger, true, Field(&Scenario::jammer, &JammerParams::ny)},
        {"power_w", Kind::kNumber, true, Field(&Scenario::jammer, &JammerParams::power_w)}}},
      {"user", {{"position_m", Kind::kVector3, true, Field(&Scenario::user, &UserParams::position_m)}}},
      {"eve",
       {{"nominal_position_m", Kind::kVector3, true, Field(&Scenario::eve, &EveParams::nominal_position_m)},
        {"radius_m", Kind::kNumber, true, Field(&Scenario::eve, &EveParams::radius_m)}}},
      {"path_loss",
       {{"bs_user", Kind::kNumber, true, Field(&Scenario::path_loss, &PathLossParams::bs_user)},
        {"bs_eve", Kind::kNumber, true, Field(&Scenario::path_loss, &PathLossParams::bs_eve)},
        {"jammer_user", Kind::kNumber, true, Field(&Scenario::path_loss, &PathLossParams::jammer_user)},
        {"jammer_eve", Kind::kNumber, true, Field(&Scenario::path_loss, &PathLossParams::jammer_eve)}}},
      {"mission",
       {{"start_m", Kind::kVector3, true, Field(&Scenario::mission, &MissionParams::start_m)},
        {"end_m", Kind::kVector3, true, Field(&Scenario::mission, &MissionParams::end_m)},
        {"altitude_m", Kind::kNumber, true, Field(&Scenario::mission, &MissionParams::altitude_m)},
        {"flight_time_s", Kind::kNumber, true, Field(&Scenario::mission, &MissionParams::flight_time_s)},
        {"num_slots", Kind::kInteger, true, Field(&Scenario::mission, &MissionParams::num_slots)},
        {"max_speed_mps", Kind::kNumber, true, Field(&Scenario::mission, &MissionParams::max_speed_mps)}}},
      {"propulsion",
       {{"p0_w", Kind::kNumber, true, Field(&Scenario::propulsion, &PropulsionParams::p0_w)},
        {"p1_w", Kind::kNumber, true, Field(&Scenario::propulsion, &PropulsionParams::p1_w)},
        {"u_tip_sq_m2_per_s2", Kind::kNumber, true, Field(&Scenario::propulsion, &PropulsionParams::u_tip_sq_m2_per_s2)},
        {"v0_mps", Kind::kNumber, true, Field(&Scenario::propulsion, &PropulsionParams::v0_mps)},
        {"drag_ratio", Kind::kNumber, true, Field(&Scenario::propulsion, &PropulsionParams::drag_ratio)},
        {"air_density_kg_per_m3", Kind::kNumber, true,
         Field(&Scenario::propulsion, &PropulsionParams::air_density_kg_per_m3)},
        {"rotor_solidity", Kind::kNumber, true, Field(&Scenario::propulsion, &PropulsionParams::rotor_solidity)},
        {"rotor_disc_area_m2", Kind::kNumber, true, Field(&Scenario::propulsion, &PropulsionParams::rotor_disc_area_m2)}}},
      {"ma_rotation",
       {{"base_power_w", Kind::kNumber, true, Field(&Scenario::ma_rotation, &MaRotationParams::base_power_w)},
        {"zeta_w_per_rad", Kind::kNumber, true, Field(&Scenario::ma_rotation, &MaRotationParams::zeta_w_per_rad)},
        {"xi_w_per_rad", Kind::kNumber, true, Field(&Scenario::ma_rotation, &MaRotationParams::xi_w_per_rad)},
        {"omega_x_rad_per_s", Kind::kNumber, false, Field(&Scenario::ma_rotation, &MaRotationParams::omega_x_rad_per_s)},
        {"omega_z_rad_per_s", Kind::kNumber, false, Field(&Scenario::ma_rotation, &MaRotationParams::omega_z_rad_per_s)},
        {"initial_angles_rad", Kind::kVector3, false, Field(&Scenario::initial_angles_rad)}}},
      {"dynamics",
       {{"mass_kg", Kind::kNumber, false, Field(&Scenario::dynamics, &RotorDynamicsParams::mass_kg)},
        {"max_accel_mps2", Kind::kNumber, false, Field(&Scenario::dynamics, &RotorDynamicsParams::max_accel_mps2)},
        {"position_gain_per_s2", Kind::kNumber, false,
         Field(&Scenario::dynamics, &RotorDynamicsParams::position_gain_per_s2)},
        {"velocity_gain_per_s", Kind::kNumber, false,
         Field(&Scenario::dynamics, &RotorDynamicsParams::velocity_gain_per_s)},
        {"gravity_mps2", Kind::kNumber, false, Field(&Scenario::dynamics, &RotorDynamicsParams::gravity_mps2)},
        {"rtol", Kind::kNumber, false, Field(&Scenario::dynamics, &RotorDynamicsParams::rtol)},
        {"atol", Kind::kNumber, false, Field(&Scenario::dynamics, &RotorDynamicsParams::atol)}}},
      // Last, so the writer can append the obstacle lists (kObstacleLists)
      // to the open section.
      {"environment",
       {{"resolution_m", Kind::kNumber, false, Field(&Scenario::environment, &EnvironmentParams::resolution_m)},
        {"blocked_loss_db", Kind::kNumber, false, Field(&Scenario::environment, &EnvironmentParams::blocked_loss_db)},
        {"loss_db_per_m", Kind::kNumber, false, Field(&Scenario::environment, &EnvironmentParams::loss_db_per_m)},
        {"safety_radius_m", Kind::kNumber, false, Field(&Scenario::environment, &EnvironmentParams::safety_radius_m)},
        {"map_file", Kind::kString, false, Field(&Scenario::environment, &EnvironmentParams::map_file)}}},
  };
  return schema;
}

// environment's lists of obstacles: each a list of mappings whose keys are
// numbers or [x, y] pairs, every key required. One table for the loader and
// every writer (ForEachObstacleList).
template <typename T>
struct ObstacleKey {
  const char* name;
  double T::*number;            // a number, or
  Eigen::Vector2d T::*pair;     // an [x, y] pair
};
const std::vector<ObstacleKey<BoxObstacle>> kBoxKeys = {{"min_xy_m", nullptr, &BoxObstacle::min_xy_m},
                                                        {"max_xy_m", nullptr, &BoxObstacle::max_xy_m},
                                                        {"height_m", &BoxObstacle::height_m, nullptr}};
const std::vector<ObstacleKey<CylinderObstacle>> kCylinderKeys = {
    {"center_xy_m", nullptr, &CylinderObstacle::center_xy_m},
    {"radius_m", &CylinderObstacle::radius_m, nullptr},
    {"height_m", &CylinderObstacle::height_m, nullptr}};
constexpr const char* kObstacleLists[] = {"boxes", "cylinders"};

template <typename T>
ObstacleFields FieldsOf(const T& obstacle, const std::vector<ObstacleKey<T>>& keys) {
  ObstacleFields out;
  for (const ObstacleKey<T>& k : keys) {
    if (k.number) {
      out.emplace_back(k.name, obstacle.*k.number);
    } else {
      out.emplace_back(k.name, obstacle.*k.pair);
    }
  }
  return out;
}

// Defaults of the optional keys (documented in docs/scenario.md).
Scenario OptionalDefaults() {
  Scenario s;
  s.name = "unnamed";
  s.ma_rotation.omega_x_rad_per_s = std::numbers::pi;
  s.ma_rotation.omega_z_rad_per_s = std::numbers::pi;
  s.initial_angles_rad.setZero();
  s.dynamics = RotorDynamicsParams{};
  return s;
}

class Loader {
 public:
  explicit Loader(std::string source) : source_(std::move(source)) {}

  Scenario Load(const std::string& text) {
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      Error(e.mark, "YAML syntax error: " + e.msg);
      Throw();
    }
    if (!root.IsMap()) {
      Error(root.Mark(), "the scenario must be a YAML mapping of sections (see docs/scenario.md)");
      Throw();
    }
    Scenario s = OptionalDefaults();
    const std::vector<Section>& schema = Schema();
    std::vector<std::string> top_names;
    for (const Section& sec : schema) {
      if (*sec.name) top_names.push_back(sec.name);
      else for (const Key& k : sec.keys) top_names.push_back(k.name);
    }
    CheckKeys(root, "", top_names);
    for (const Section& sec : schema) {
      if (!*sec.name) {
        ReadKeys(root, "", sec.keys, s);
        continue;
      }
      const YAML::Node node = static_cast<const YAML::Node&>(root)[sec.name];
      if (!node) {
        // A section whose keys are all optional may be left out whole.
        const bool all_optional =
            std::none_of(sec.keys.begin(), sec.keys.end(), [](const Key& k) { return k.required; });
        if (!all_optional) Error(root.Mark(), "missing section '" + std::string(sec.name) + "'");
        continue;
      }
      if (!node.IsMap()) {
        Error(node.Mark(), "'" + std::string(sec.name) + "' must be a mapping of keys");
        continue;
      }
      std::vector<std::string> names;
      for (const Key& k : sec.keys) names.push_back(k.name);
      const bool environment = std::string(sec.name) == "environment";
      if (environment) names.insert(names.end(), std::begin(kObstacleLists), std::end(kObstacleLists));
      CheckKeys(node, std::string(sec.name) + ".", names);
      ReadKeys(node, std::string(sec.name) + ".", sec.keys, s);
      if (environment) ReadObstacles(node, s.environment);
    }
    // Range rules run even after other errors, so one pass lists every
    // problem; once something failed to read, only rules on values that were
    // read are reported (the rest would be about stand-in defaults).
    const bool all_read = errors_.empty();
    for (const FieldIssue& issue : s.Check()) {
      const auto it = marks_.find(issue.field);
      if (it == marks_.end() && !all_read) continue;
      Error(it != marks_.end() ? it->second : root.Mark(), issue.field + " = " + issue.value + ": " + issue.rule);
    }
    Throw();
    return s;
  }

 private:
  void Error(const YAML::Mark& mark, const std::string& what) {
    std::ostringstream os;
    os << source_;
    if (!mark.is_null()) os << ':' << mark.line + 1 << ':' << mark.column + 1;  // yaml-cpp marks are 0-based
    os << ": error: " << what;
    errors_.push_back(os.str());
  }

  void Throw() {
    if (errors_.empty()) return;
    std::string msg;
    for (const std::string& e : errors_) msg += (msg.empty() ? "" : "\n") + e;
    throw InputError(msg);
  }

  void CheckKeys(const YAML::Node& map, const std::string& prefix, const std::vector<std::string>& valid) {
    std::map<std::string, YAML::Mark> seen;
    for (const auto& kv : map) {
      if (!kv.first.IsScalar()) {
        Error(kv.first.Mark(), "keys must be plain names");
        continue;
      }
      const std::string key = kv.first.Scalar();
      if (!seen.emplace(key, kv.first.Mark()).second) {
        Error(kv.first.Mark(), "duplicate key '" + prefix + key + "' (first given at line " +
                                   std::to_string(seen[key].line + 1) + ")");
        continue;
      }
      if (std::find(valid.begin(), valid.end(), key) != valid.end()) continue;
      std::string msg = "unknown key '" + prefix + key + "'";
      const auto closest = std::min_element(valid.begin(), valid.end(), [&key](const auto& a, const auto& b) {
        return EditDistance(key, a) < EditDistance(key, b);
      });
      if (closest != valid.end() && EditDistance(key, *closest) <= std::max<size_t>(3, key.size() / 2)) {
        msg += "; did you mean '" + prefix + *closest + "'?";
      } else {
        msg += "; valid keys here: ";
        for (size_t i = 0; i < valid.size(); ++i) msg += (i ? ", " : "") + valid[i];
      }
      Error(kv.first.Mark(), msg);
    }
  }

  // A quoted or !!str-tagged scalar is a string even if it reads as a number.
  static bool PlainOrNumericTag(const YAML::Node& node) {
    const std::string& tag = node.Tag();
    return tag == "?" || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
  }

  bool Number(const YAML::Node& node, const std::string& path, double& out) {
    if (!node.IsScalar()) {
      Error(node.Mark(), "'" + path + "' must be a number");
      return false;
    }
    if (!PlainOrNumericTag(node)) {
      Error(node.Mark(), "'" + path + "' must be a number, found the string \"" + node.Scalar() + "\"");
      return false;
    }
    try {
      out = node.as<double>();
    } catch (const YAML::Exception&) {
      const bool overflow = node.Scalar().find_first_of("eE") != std::string::npos &&
                            node.Scalar().find_first_not_of("+-.0123456789eE") == std::string::npos;
      Error(node.Mark(), "'" + path + "' must be a number, found '" + node.Scalar() + "'" +
                             (overflow ? " (out of the range of a double)" : ""));
      return false;
    }
    if (!std::isfinite(out)) {
      Error(node.Mark(), "'" + path + "' = " + node.Scalar() + ": must be a finite number");
      return false;
    }
    return true;
  }

  // A list of [x, y] pairs of numbers.
  bool Pair(const YAML::Node& node, const std::string& path, Eigen::Vector2d& out) {
    if (!node || !node.IsSequence() || node.size() != 2) {
      Error(node ? node.Mark() : YAML::Mark::null_mark(), "'" + path + "' must be a list of 2 numbers [x, y]");
      return false;
    }
    bool ok = Number(node[0], path + "[0]", out.x());
    return Number(node[1], path + "[1]", out.y()) && ok;
  }

  // environment.boxes: [{min_xy_m: [x, y], max_xy_m: [x, y], height_m: h}, ...]
  // and environment.cylinders: [{center_xy_m: [x, y], radius_m: r, height_m: h}, ...]
  // (kBoxKeys, kCylinderKeys).
  void ReadObstacles(const YAML::Node& env, EnvironmentParams& e) {
    ReadObstacleList(env, "boxes", kBoxKeys, e.boxes);
    ReadObstacleList(env, "cylinders", kCylinderKeys, e.cylinders);
  }

  template <typename T>
  void ReadObstacleList(const YAML::Node& env, const char* list, const std::vector<ObstacleKey<T>>& keys,
                        std::vector<T>& out) {
    const YAML::Node items = env[list];
    if (!items) return;
    const std::string base = std::string("environment.") + list;
    if (!items.IsSequence()) {
      Error(items.Mark(), "'" + base + "' must be a list of obstacles");
      return;
    }
    std::vector<std::string> names;
    for (const ObstacleKey<T>& k : keys) names.push_back(k.name);
    std::string listed;
    for (const std::string& n : names) listed += (listed.empty() ? "" : ", ") + n;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const YAML::Node item = items[i];
      const std::string path = base + "[" + std::to_string(i) + "]";
      if (!item.IsMap()) {
        Error(item.Mark(), "'" + path + "' must be a mapping with keys " + listed);
        continue;
      }
      CheckKeys(item, path + ".", names);
      T obstacle{};
      for (const ObstacleKey<T>& k : keys) {
        const std::string key_path = path + "." + k.name;
        const YAML::Node node = item[k.name];
        if (!node) {
          Error(item.Mark(), "missing required key '" + key_path + "'");
          continue;
        }
        const bool ok = k.number ? Number(node, key_path, obstacle.*k.number) : Pair(node, key_path, obstacle.*k.pair);
        if (ok) marks_[key_path] = node.Mark();
      }
      out.push_back(obstacle);
    }
  }

  void ReadKeys(const YAML::Node& map, const std::string& prefix, const std::vector<Key>& keys, Scenario& s) {
    for (const Key& key : keys) {
      const std::string path = prefix + key.name;
      const YAML::Node node = map[key.name];
      if (!node) {
        if (key.required) Error(map.Mark(), "missing required key '" + path + "'");
        continue;
      }
      void* target = key.field(s);
      const size_t errors_before = errors_.size();
      switch (key.kind) {
        case Kind::kNumber: {
          double v = 0.0;
          if (Number(node, path, v)) *static_cast<double*>(target) = v;
          break;
        }
        case Kind::kInteger: {
          if (!node.IsScalar() || !PlainOrNumericTag(node)) {
            Error(node.Mark(), "'" + path + "' must be an integer");
            break;
          }
          try {
            *static_cast<int*>(target) = node.as<int>();
          } catch (const YAML::Exception&) {
            const bool digits = node.Scalar().find_first_not_of("+-0123456789") == std::string::npos;
            Error(node.Mark(), "'" + path + "' must be an integer, found '" + node.Scalar() + "'" +
                                   (digits ? " (out of the range of an integer)" : ""));
          }
          break;
        }
        case Kind::kVector3: {
          if (!node.IsSequence() || node.size() != 3) {
            Error(node.Mark(), "'" + path + "' must be a list of 3 numbers [x, y, z]");
            break;
          }
          Eigen::Vector3d v;
          bool ok = true;
          for (int i = 0; i < 3; ++i) ok = Number(node[i], path + "[" + std::to_string(i) + "]", v[i]) && ok;
          if (ok) *static_cast<Eigen::Vector3d*>(target) = v;
          break;
        }
        case Kind::kString: {
          if (!node.IsScalar()) {
            Error(node.Mark(), "'" + path + "' must be a string");
            break;
          }
          *static_cast<std::string*>(target) = node.Scalar();
          break;
        }
      }
      if (errors_.size() == errors_before) marks_[path] = node.Mark();
    }
  }

  std::string source_;
  std::vector<std::string> errors_;
  std::map<std::string, YAML::Mark> marks_;
};

}  // namespace

Scenario LoadScenarioYaml(const std::string& text, const std::string& source) { return Loader(source).Load(text); }

Scenario LoadScenarioFile(const std::string& path) {
  if (std::filesystem::is_directory(path)) throw InputError(path + ": is a directory, not a scenario file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open scenario file: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().find_first_not_of(" \t\r\n") == std::string::npos) {
    throw InputError(path + ": the scenario file is empty (start from `uavsec scenario show`)");
  }
  Scenario s = LoadScenarioYaml(text.str(), path);
  // A relative map file is relative to the scenario file, as a reader of it expects.
  std::string& map = s.environment.map_file;
  if (!map.empty() && std::filesystem::path(map).is_relative()) {
    map = (std::filesystem::path(path).parent_path() / map).lexically_normal().string();
  }
  return s;
}

void ForEachScenarioKey(const Scenario& scenario,
                        const std::function<void(const char*, const char*, const ScenarioValue&)>& visit) {
  Scenario s = scenario;  // Key::field hands out mutable addresses
  for (const Section& sec : Schema()) {
    for (const Key& key : sec.keys) {
      void* v = key.field(s);
      switch (key.kind) {
        case Kind::kNumber: visit(sec.name, key.name, *static_cast<double*>(v)); break;
        case Kind::kInteger: visit(sec.name, key.name, *static_cast<int*>(v)); break;
        case Kind::kString: visit(sec.name, key.name, *static_cast<std::string*>(v)); break;
        case Kind::kVector3: visit(sec.name, key.name, *static_cast<Eigen::Vector3d*>(v)); break;
      }
    }
  }
}

std::string ScenarioToYaml(const Scenario& scenario) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  std::string open_section;
  ForEachScenarioKey(scenario, [&](const char* section, const char* key, const ScenarioValue& value) {
    if (open_section != section) {
      if (!open_section.empty()) out << YAML::EndMap;
      open_section = section;
      out << YAML::Key << section << YAML::Value << YAML::BeginMap;
    }
    out << YAML::Key << key << YAML::Value;
    if (const auto* d = std::get_if<double>(&value)) out << *d;
    else if (const auto* i = std::get_if<int>(&value)) out << *i;
    else if (const auto* str = std::get_if<std::string>(&value)) out << YAML::DoubleQuoted << *str;
    else {
      const auto& q = std::get<Eigen::Vector3d>(value);
      out << YAML::Flow << YAML::BeginSeq << q.x() << q.y() << q.z() << YAML::EndSeq;
    }
  });
  // The environment's obstacle lists close its section (it is the schema's last).
  ForEachObstacleList(scenario, [&out](const char* list, const std::vector<ObstacleFields>& obstacles) {
    out << YAML::Key << list << YAML::Value << YAML::BeginSeq;
    for (const ObstacleFields& fields : obstacles) {
      out << YAML::Flow << YAML::BeginMap;
      for (const auto& [key, value] : fields) {
        out << YAML::Key << key << YAML::Value;
        if (const double* v = std::get_if<double>(&value)) {
          out << *v;
        } else {
          const Eigen::Vector2d& p = std::get<Eigen::Vector2d>(value);
          out << YAML::Flow << YAML::BeginSeq << p.x() << p.y() << YAML::EndSeq;
        }
      }
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
  });
  if (!open_section.empty()) out << YAML::EndMap;
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

void ForEachObstacleList(const Scenario& scenario,
                         const std::function<void(const char* list, const std::vector<ObstacleFields>& obstacles)>& visit) {
  std::vector<ObstacleFields> boxes, cylinders;
  for (const BoxObstacle& b : scenario.environment.boxes) boxes.push_back(FieldsOf(b, kBoxKeys));
  for (const CylinderObstacle& c : scenario.environment.cylinders) cylinders.push_back(FieldsOf(c, kCylinderKeys));
  visit(kObstacleLists[0], boxes);
  visit(kObstacleLists[1], cylinders);
}

}  // namespace uavsec
