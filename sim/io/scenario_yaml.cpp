// Over 500 lines: the schema tables (flat keys and obstacle lists), the strict
// reader that reports by file and line, and the writers that must match it
// share the tables' private types; split, those would move into a header.
#include "sim/io/scenario_yaml.hpp"

#include <algorithm>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "models/nearest_name.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/map_io.hpp"

namespace uavsec {
namespace {

// How a key's value is read into the scenario.
enum class Kind { kNumber, kInteger, kVector3, kString };

struct Key {
  const char* name;
  Kind kind;
  bool required;
  std::function<void*(Scenario&)> field;  // address of the target member
  const char* doc;                        // one line: symbol, meaning, unit (scenario show prints it)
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
      {"", {{"name", Kind::kString, false, Field(&Scenario::name), "change it for your own scenario: outputs and plan files record this name"}}},
      {"radio",
       {{"frequency_hz", Kind::kNumber, true, Field(&Scenario::radio, &RadioParams::frequency_hz), "f, carrier frequency [Hz]"},
        {"noise_user_dbm", Kind::kNumber, true, Field(&Scenario::radio, &RadioParams::noise_user_dbm), "sigma_u^2, noise power at the user [dBm]"},
        {"noise_eve_dbm", Kind::kNumber, true, Field(&Scenario::radio, &RadioParams::noise_eve_dbm), "sigma_e^2, noise power at the eve [dBm]"}}},
      {"base_station",
       {{"position_m", Kind::kVector3, true, Field(&Scenario::base_station, &BaseStationParams::position_m), "q_B, base station position; z is its height H_B > 0 [m]"},
        {"num_antennas", Kind::kInteger, true, Field(&Scenario::base_station, &BaseStationParams::num_antennas), "N_B, antennas of the BS (ULA along x, half-wavelength spacing)"},
        {"power_w", Kind::kNumber, true, Field(&Scenario::base_station, &BaseStationParams::power_w), "P_B, BS transmit power [W]"}}},
      {"jammer",
       {{"nx", Kind::kInteger, true, Field(&Scenario::jammer, &JammerParams::nx), "N_x, MA panel elements along the panel x axis"},
        {"ny", Kind::kInteger, true, Field(&Scenario::jammer, &JammerParams::ny), "N_y, MA panel elements along the panel y axis (N_MA = nx ny)"},
        {"power_w", Kind::kNumber, true, Field(&Scenario::jammer, &JammerParams::power_w), "P_J, the jamming beam's power limit, ||w||^2 <= P_J [W]"}}},
      {"user", {{"position_m", Kind::kVector3, true, Field(&Scenario::user, &UserParams::position_m), "q_u, the legitimate user, on the ground (z = 0) [m]"}}},
      {"eve",
       {{"nominal_position_m", Kind::kVector3, true, Field(&Scenario::eve, &EveParams::nominal_position_m), "qe~, the eve's estimated position, on the ground [m]"},
        {"radius_m", Kind::kNumber, true, Field(&Scenario::eve, &EveParams::radius_m), "eps, the eve is anywhere within this distance of the estimate [m]"}}},
      {"path_loss",
       {{"bs_user", Kind::kNumber, true, Field(&Scenario::path_loss, &PathLossParams::bs_user), "alpha_Bu, path-loss exponent BS -> user"},
        {"bs_eve", Kind::kNumber, true, Field(&Scenario::path_loss, &PathLossParams::bs_eve), "alpha_Be, path-loss exponent BS -> eve"},
        {"jammer_user", Kind::kNumber, true, Field(&Scenario::path_loss, &PathLossParams::jammer_user), "alpha_Ju, path-loss exponent UAV -> user"},
        {"jammer_eve", Kind::kNumber, true, Field(&Scenario::path_loss, &PathLossParams::jammer_eve), "alpha_Je, path-loss exponent UAV -> eve"}}},
      {"mission",
       {{"start_m", Kind::kVector3, true, Field(&Scenario::mission, &MissionParams::start_m), "q_I, where the UAV starts; z = altitude_m [m]"},
        {"end_m", Kind::kVector3, true, Field(&Scenario::mission, &MissionParams::end_m), "q_F, where it must end; z = altitude_m [m]"},
        {"altitude_m", Kind::kNumber, true, Field(&Scenario::mission, &MissionParams::altitude_m), "H_J, the flight altitude [m]"},
        {"flight_time_s", Kind::kNumber, true, Field(&Scenario::mission, &MissionParams::flight_time_s), "T, mission duration [s]"},
        {"num_slots", Kind::kInteger, true, Field(&Scenario::mission, &MissionParams::num_slots), "N, time slots (dt = T / N)"},
        {"max_speed_mps", Kind::kNumber, true, Field(&Scenario::mission, &MissionParams::max_speed_mps), "V_max, speed limit [m/s]"}}},
      {"propulsion",
       {{"p0_w", Kind::kNumber, true, Field(&Scenario::propulsion, &PropulsionParams::p0_w), "P_0, blade profile power in hover [W]"},
        {"p1_w", Kind::kNumber, true, Field(&Scenario::propulsion, &PropulsionParams::p1_w), "P_1, induced power in hover [W]"},
        {"u_tip_sq_m2_per_s2", Kind::kNumber, true, Field(&Scenario::propulsion, &PropulsionParams::u_tip_sq_m2_per_s2), "U_tip^2, rotor blade tip speed squared [m^2/s^2]"},
        {"v0_mps", Kind::kNumber, true, Field(&Scenario::propulsion, &PropulsionParams::v0_mps), "v_0, mean rotor induced velocity in hover [m/s]"},
        {"drag_ratio", Kind::kNumber, true, Field(&Scenario::propulsion, &PropulsionParams::drag_ratio), "r_drag, fuselage drag ratio"},
        {"air_density_kg_per_m3", Kind::kNumber, true,
         Field(&Scenario::propulsion, &PropulsionParams::air_density_kg_per_m3), "rho, air density [kg/m^3]"},
        {"rotor_solidity", Kind::kNumber, true, Field(&Scenario::propulsion, &PropulsionParams::rotor_solidity), "S, rotor solidity"},
        {"rotor_disc_area_m2", Kind::kNumber, true, Field(&Scenario::propulsion, &PropulsionParams::rotor_disc_area_m2), "A, rotor disc area [m^2]"}}},
      {"ma_rotation",
       {{"base_power_w", Kind::kNumber, true, Field(&Scenario::ma_rotation, &MaRotationParams::base_power_w), "P_base, the rotation motor's standing power [W]"},
        {"zeta_w_per_rad", Kind::kNumber, true, Field(&Scenario::ma_rotation, &MaRotationParams::zeta_w_per_rad), "zeta, power per radian turned about X' [W/rad]"},
        {"xi_w_per_rad", Kind::kNumber, true, Field(&Scenario::ma_rotation, &MaRotationParams::xi_w_per_rad), "xi, power per radian turned about Z' [W/rad]"},
        {"omega_x_rad_per_s", Kind::kNumber, false, Field(&Scenario::ma_rotation, &MaRotationParams::omega_x_rad_per_s), "optional: panel rate limit about X' [rad/s]"},
        {"omega_z_rad_per_s", Kind::kNumber, false, Field(&Scenario::ma_rotation, &MaRotationParams::omega_z_rad_per_s), "optional: panel rate limit about Z' [rad/s]"},
        {"initial_angles_rad", Kind::kVector3, false, Field(&Scenario::initial_angles_rad), "optional: phi[0] = (phi_x, phi_y, phi_z); phi_y = 0 [rad]"}}},
      {"dynamics",
       {{"mass_kg", Kind::kNumber, false, Field(&Scenario::dynamics, &RotorDynamicsParams::mass_kg), "optional: UAV mass of the flight model [kg]"},
        {"max_accel_mps2", Kind::kNumber, false, Field(&Scenario::dynamics, &RotorDynamicsParams::max_accel_mps2), "optional: acceleration limit of the flight model [m/s^2]"},
        {"position_gain_per_s2", Kind::kNumber, false,
         Field(&Scenario::dynamics, &RotorDynamicsParams::position_gain_per_s2), "optional: tracking controller k_p [1/s^2]"},
        {"velocity_gain_per_s", Kind::kNumber, false,
         Field(&Scenario::dynamics, &RotorDynamicsParams::velocity_gain_per_s), "optional: tracking controller k_d [1/s]"},
        {"gravity_mps2", Kind::kNumber, false, Field(&Scenario::dynamics, &RotorDynamicsParams::gravity_mps2), "optional: g [m/s^2]"},
        {"rtol", Kind::kNumber, false, Field(&Scenario::dynamics, &RotorDynamicsParams::rtol), "optional: ODE relative tolerance (SUNDIALS ERKStep)"},
        {"atol", Kind::kNumber, false, Field(&Scenario::dynamics, &RotorDynamicsParams::atol), "optional: ODE absolute tolerance"}}},
      // Last, so the writer can append the obstacle lists (kObstacleLists)
      // to the open section.
      {"environment",
       {{"resolution_m", Kind::kNumber, false, Field(&Scenario::environment, &EnvironmentParams::resolution_m), "optional: voxel edge of the built map [m]"},
        {"blocked_loss_db", Kind::kNumber, false, Field(&Scenario::environment, &EnvironmentParams::blocked_loss_db), "optional: extra loss of a link through a building [dB]"},
        {"loss_db_per_m", Kind::kNumber, false, Field(&Scenario::environment, &EnvironmentParams::loss_db_per_m), "optional: if > 0, loss per metre inside buildings instead [dB/m]"},
        {"safety_radius_m", Kind::kNumber, false, Field(&Scenario::environment, &EnvironmentParams::safety_radius_m), "optional: clearance kept from every obstacle [m]"},
        {"map_file", Kind::kString, false, Field(&Scenario::environment, &EnvironmentParams::map_file), "optional: an OctoMap (.bt/.ot) merged in, relative to this file"}}},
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
      if (const std::string closest = NearestName(key, valid); !closest.empty()) {
        msg += "; did you mean '" + prefix + closest + "'?";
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

std::vector<std::string> ScenarioKeyPaths() {
  std::vector<std::string> out;
  for (const Section& sec : Schema()) {
    for (const Key& key : sec.keys) {
      const std::string path = *sec.name ? std::string(sec.name) + "." + key.name : std::string(key.name);
      out.push_back(path);
      if (key.kind == Kind::kVector3) {
        for (int i = 0; i < 3; ++i) out.push_back(path + "[" + std::to_string(i) + "]");
      }
    }
  }
  return out;
}

namespace {

// The whole of `text` (spaces around it aside) as a number of type T, with
// one optional '+' (from_chars takes none; "+-5" is not a number).
template <typename T>
bool ParseWhole(const std::string& text, T& out) {
  const std::size_t b = text.find_first_not_of(" \t");
  const std::size_t e = text.find_last_not_of(" \t");
  if (b == std::string::npos) return false;
  const char* first = text.data() + b;
  const char* last = text.data() + e + 1;
  if (*first == '+' && last - first > 1 && first[1] != '-' && first[1] != '+') ++first;
  const auto r = std::from_chars(first, last, out);
  return r.ec == std::errc() && r.ptr == last;
}

bool ParseFiniteNumber(const std::string& text, double& out) { return ParseNumberText(text, out) && std::isfinite(out); }

}  // namespace

bool ParseNumberText(const std::string& text, double& out) { return ParseWhole(text, out); }

std::string SetScenarioKey(Scenario& scenario, const std::string& key, const std::string& value) {
  // "section.key" or "section.key[i]".
  std::string path = key;
  int coordinate = -1;
  if (const std::size_t open = key.find('['); open != std::string::npos) {
    const std::string index = key.substr(open + 1);
    if (index.size() != 2 || index[1] != ']' || index[0] < '0' || index[0] > '2') {
      return "'" + key + "': a coordinate is written [0], [1] or [2]";
    }
    coordinate = index[0] - '0';
    path = key.substr(0, open);
  }
  for (const Section& sec : Schema()) {
    for (const Key& k : sec.keys) {
      const std::string name = *sec.name ? std::string(sec.name) + "." + k.name : std::string(k.name);
      if (name != path) continue;
      if (coordinate >= 0 && k.kind != Kind::kVector3) return "'" + path + "' is not a position: it has no [" + std::to_string(coordinate) + "]";
      void* target = k.field(scenario);
      switch (k.kind) {
        case Kind::kNumber: {
          double v = 0.0;
          if (!ParseFiniteNumber(value, v)) return "'" + key + "' must be a finite number, found '" + value + "'";
          *static_cast<double*>(target) = v;
          return "";
        }
        case Kind::kInteger: {
          int v = 0;
          if (!ParseWhole(value, v)) {
            return "'" + key + "' must be an integer, found '" + value + "'";
          }
          *static_cast<int*>(target) = v;
          return "";
        }
        case Kind::kVector3: {
          auto& q = *static_cast<Eigen::Vector3d*>(target);
          if (coordinate >= 0) {
            double v = 0.0;
            if (!ParseFiniteNumber(value, v)) return "'" + key + "' must be a finite number, found '" + value + "'";
            q[coordinate] = v;
            return "";
          }
          // "[x, y, z]"
          const std::size_t b = value.find_first_not_of(' '), e = value.find_last_not_of(' ');
          if (b == std::string::npos || value[b] != '[' || value[e] != ']') {
            return "'" + key + "' must be a position [x, y, z], found '" + value + "'";
          }
          Eigen::Vector3d v;
          std::size_t start = b + 1;
          for (int i = 0; i < 3; ++i) {
            const std::size_t comma = i < 2 ? value.find(',', start) : e;
            if (comma == std::string::npos || comma > e || !ParseFiniteNumber(value.substr(start, comma - start), v[i])) {
              return "'" + key + "' must be a position [x, y, z] of 3 finite numbers, found '" + value + "'";
            }
            start = comma + 1;
          }
          q = v;
          return "";
        }
        case Kind::kString: *static_cast<std::string*>(target) = value; return "";
      }
    }
  }
  if (path == "environment.boxes" || path == "environment.cylinders") {
    return "'" + path + "' is a list of obstacles: edit it in the scenario file";
  }
  std::string msg = "unknown scenario key '" + key + "'";
  if (const std::string closest = NearestName(key, ScenarioKeyPaths()); !closest.empty()) {
    msg += "; did you mean '" + closest + "'?";
  } else {
    msg += " (uavsec scenario show lists every key)";
  }
  return msg;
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

namespace {

// The shortest text that reads back as exactly `v` (std::to_chars), with
// ".0" before a bare exponent so that YAML 1.1 readers (PyYAML) read a
// number too ("1e-08" would be a string there; "1.0e-08" is a float).
std::string ShortestNumber(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string t(buf, r.ptr);
  const auto e = t.find('e');
  if (e != std::string::npos && t.find('.') == std::string::npos) t.insert(e, ".0");
  return t;
}

std::string Quoted(const std::string& text) {
  YAML::Emitter e;
  e << YAML::DoubleQuoted << text;
  return e.c_str();
}

// "key: value" padded so that the comments line up, then "# doc".
void KeyLine(std::string& out, const std::string& indent, const std::string& key, const std::string& value,
             const char* doc) {
  std::string line = indent + key + ": " + value;
  if (doc && *doc) {
    line.resize(std::max<std::size_t>(line.size() + 2, 36), ' ');
    line += std::string("# ") + doc;
  }
  out += line + "\n";
}

}  // namespace

std::string ScenarioToYaml(const Scenario& scenario) {
  Scenario s = scenario;  // Key::field hands out mutable addresses
  std::string out =
      "# A uavsec scenario (schema, units and rules: docs/scenario.md). Keys marked optional may be left\n"
      "# out; unknown keys are errors. Check an edited file with: uavsec scenario check FILE\n";
  for (const Section& sec : Schema()) {
    const std::string indent = *sec.name ? "  " : "";
    if (*sec.name) out += std::string("\n") + sec.name + ":\n";
    for (const Key& key : sec.keys) {
      void* v = key.field(s);
      std::string value;
      switch (key.kind) {
        case Kind::kNumber: value = ShortestNumber(*static_cast<double*>(v)); break;
        case Kind::kInteger: value = std::to_string(*static_cast<int*>(v)); break;
        case Kind::kString: value = Quoted(*static_cast<std::string*>(v)); break;
        case Kind::kVector3: {
          const auto& q = *static_cast<Eigen::Vector3d*>(v);
          value = "[" + ShortestNumber(q.x()) + ", " + ShortestNumber(q.y()) + ", " + ShortestNumber(q.z()) + "]";
          break;
        }
      }
      KeyLine(out, indent, key.name, value, key.doc);
    }
  }
  // The environment's obstacle lists close its section (it is the schema's last).
  ForEachObstacleList(scenario, [&out](const char* list, const std::vector<ObstacleFields>& obstacles) {
    const char* doc = std::string(list) == "boxes"
                          ? "optional: buildings {min_xy_m: [x, y], max_xy_m: [x, y], height_m: h} [m]"
                          : "optional: towers {center_xy_m: [x, y], radius_m: r, height_m: h} [m]";
    if (obstacles.empty()) {
      KeyLine(out, "  ", list, "[]", doc);
      return;
    }
    KeyLine(out, "  ", list, "", doc);
    for (const ObstacleFields& fields : obstacles) {
      std::string item;
      for (const auto& [key, value] : fields) {
        item += std::string(item.empty() ? "" : ", ") + key + ": ";
        if (const double* v = std::get_if<double>(&value)) {
          item += ShortestNumber(*v);
        } else {
          const Eigen::Vector2d& p = std::get<Eigen::Vector2d>(value);
          item += "[" + ShortestNumber(p.x()) + ", " + ShortestNumber(p.y()) + "]";
        }
      }
      out += "    - {" + item + "}\n";
    }
  });
  return out;
}

std::string ScenarioFingerprint(const Scenario& scenario) {
  std::string text;
  auto number = [&text](double v) {
    char buf[32];
    const int len = std::snprintf(buf, sizeof buf, "%.17g", v);
    text.append(buf, len);
  };
  ForEachScenarioKey(scenario, [&](const char* section, const char* key, const ScenarioValue& value) {
    if (!*section && std::string(key) == "name") return;
    text += std::string(section) + "." + key + "=";
    if (const auto* d = std::get_if<double>(&value)) number(*d);
    else if (const auto* i = std::get_if<int>(&value)) text += std::to_string(*i);
    else if (const auto* str = std::get_if<std::string>(&value)) text += *str;
    else {
      const auto& q = std::get<Eigen::Vector3d>(value);
      for (int c = 0; c < 3; ++c) number(q[c]), text += ' ';
    }
    text += '\n';
  });
  ForEachObstacleList(scenario, [&](const char* list, const std::vector<ObstacleFields>& obstacles) {
    for (const ObstacleFields& fields : obstacles) {
      text += std::string(list) + ":";
      for (const auto& [key, value] : fields) {
        text += std::string(" ") + key + "=";
        if (const double* v = std::get_if<double>(&value)) number(*v);
        else number(std::get<Eigen::Vector2d>(value).x()), text += ' ', number(std::get<Eigen::Vector2d>(value).y());
      }
      text += '\n';
    }
  });
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a, 64 bits
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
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
