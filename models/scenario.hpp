#pragma once
/// @file
/// The mission scenario: every parameter of the paper's Table I plus the
/// project conventions. A plain value type; loading and writing YAML lives in
/// sim/io/scenario_yaml.hpp. Field groups and names mirror the YAML keys
/// (docs/scenario.md) so that a FieldIssue's dotted key is also the YAML path.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "models/energy.hpp"
#include "models/environment.hpp"
#include "models/propulsion.hpp"
#include "models/rotor_dynamics.hpp"
#include "models/validation.hpp"

namespace uavsec {

struct RadioParams {
  double frequency_hz{28.0e9};     ///< f
  double noise_user_dbm{-114.0};   ///< sigma_u^2
  double noise_eve_dbm{-114.0};    ///< sigma_e^2
};

struct BaseStationParams {
  Eigen::Vector3d position_m{0.0, 0.0, 12.5};  ///< q_B; z is H_B (> 0)
  int num_antennas{4};                         ///< N_B, ULA along world x
  double power_w{100.0};                       ///< P_B
};

struct JammerParams {
  int nx{4};              ///< N_x
  int ny{4};              ///< N_y
  double power_w{10.0};   ///< P_J
};

struct UserParams {
  Eigen::Vector3d position_m{100.0, 150.0, 0.0};  ///< q_u (z = 0)
};

struct EveParams {
  Eigen::Vector3d nominal_position_m{150.0, 100.0, 0.0};  ///< qe~ (z = 0)
  double radius_m{50.0};                                  ///< eps
};

struct PathLossParams {
  double bs_user{3.5};      ///< alpha_Bu
  double bs_eve{3.5};       ///< alpha_Be
  double jammer_user{2.8};  ///< alpha_Ju
  double jammer_eve{2.8};   ///< alpha_Je
};

struct MissionParams {
  Eigen::Vector3d start_m{-100.0, 0.0, 50.0};  ///< q_I
  Eigen::Vector3d end_m{300.0, 0.0, 50.0};     ///< q_F
  double altitude_m{50.0};                     ///< H_J
  double flight_time_s{40.0};                  ///< T
  int num_slots{40};                           ///< N
  double max_speed_mps{15.0};                  ///< V_max
};

/// Limits that keep a scenario within what the code is built for.
/// Array sides above 32 make the worst-case grid (finer with the array's
/// span) and each evaluation (nx ny terms) too costly to be useful.
inline constexpr int kMaxArraySide = 32;
inline constexpr int kMaxSlots = 1000000;
/// Noise powers [dBm]: far beyond any receiver, and within a double's range in W.
inline constexpr double kMinNoiseDbm = -300.0;
inline constexpr double kMaxNoiseDbm = 100.0;

/// A complete scenario. Defaults are the paper's Table I (conventions file),
/// but the YAML loader never falls back on them silently: see docs/scenario.md.
struct Scenario {
  std::string name{"paper"};
  RadioParams radio;
  BaseStationParams base_station;
  JammerParams jammer;
  UserParams user;
  EveParams eve;
  PathLossParams path_loss;
  MissionParams mission;
  PropulsionParams propulsion;
  MaRotationParams ma_rotation;
  Eigen::Vector3d initial_angles_rad{0.0, 0.0, 0.0};  ///< phi[0]; YAML ma_rotation.initial_angles_rad
  RotorDynamicsParams dynamics;  ///< the engine's flight model (YAML `dynamics:`, optional)
  /// Buildings and map (YAML `environment:`, optional; none by default).
  /// Only parameters: the map itself is built once by MakeWorld (models/world.hpp).
  EnvironmentParams environment;
  /// Every broken rule, keyed by YAML path (e.g. "eve.radius_m"). Unlike
  /// the options' Check(FieldChecker&), it returns the issues: the YAML
  /// loader maps each key path to its line in the file before reporting.
  std::vector<FieldIssue> Check() const;
  /// @throws std::invalid_argument listing every broken rule.
  void Validate() const;

  // Derived quantities (conventions, "Frames, units, time").
  double dt_s() const { return mission.flight_time_s / mission.num_slots; }
  double wavelength_m() const;
  double beta0() const;
  double noise_user_w() const;
  double noise_eve_w() const;
  double bs_height_m() const { return base_station.position_m.z(); }
  int num_ma_elements() const { return jammer.nx * jammer.ny; }
};

/// The paper's Table I, identical to scenarios/paper.yaml (a test checks it).
Scenario PaperScenario();

}  // namespace uavsec
