#include "models/scenario.hpp"

#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "models/channel.hpp"

namespace uavsec {
namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;
// A z that must be on a plane is compared with this slack (metres).
constexpr double kPlaneTol_m = 1e-9;
// Conventions: an endpoint or step is feasible within 1e-6 m.
constexpr double kDistanceTol_m = 1e-6;

bool FiniteVector(const FieldChecker& c, std::string_view field, const Eigen::Vector3d& v) {
  return c.Require(v.allFinite(), field,
                   "[" + FieldChecker::Format(v.x()) + ", " + FieldChecker::Format(v.y()) + ", " +
                       FieldChecker::Format(v.z()) + "]",
                   "every component must be a finite number");
}

void OnGround(const FieldChecker& c, std::string_view field, const Eigen::Vector3d& v) {
  if (FiniteVector(c, field, v)) {
    c.Require(std::abs(v.z()) <= kPlaneTol_m, field, "z = " + FieldChecker::Format(v.z()),
              "ground nodes must have z = 0 (the eve disk and the bound assume it)");
  }
}

}  // namespace

std::vector<FieldIssue> Scenario::Check() const {
  std::vector<FieldIssue> issues;
  const FieldChecker root(&issues, "");
  root.Require(!name.empty(), "name", "\"\"", "must not be empty");

  const FieldChecker radio_c = root.Nested("radio");
  radio_c.Positive("frequency_hz", radio.frequency_hz);
  // A noise power that underflows to 0 W (or overflows) would divide by zero
  // in every SINR: the range keeps it a positive, finite power.
  radio_c.InRange("noise_user_dbm", radio.noise_user_dbm, kMinNoiseDbm, kMaxNoiseDbm);
  radio_c.InRange("noise_eve_dbm", radio.noise_eve_dbm, kMinNoiseDbm, kMaxNoiseDbm);

  const FieldChecker bs = root.Nested("base_station");
  if (FiniteVector(bs, "position_m", base_station.position_m)) {
    bs.Require(base_station.position_m.z() > 0.0, "position_m",
               "z = " + FieldChecker::Format(base_station.position_m.z()),
               "the BS height H_B (z) must be > 0");
  }
  bs.AtLeast("num_antennas", base_station.num_antennas, 1);
  bs.Require(base_station.num_antennas <= kMaxArraySide, "num_antennas",
             std::to_string(base_station.num_antennas), "must be <= " + std::to_string(kMaxArraySide));
  bs.NonNegative("power_w", base_station.power_w);

  const FieldChecker jam = root.Nested("jammer");
  for (auto [key, value] : {std::pair{"nx", jammer.nx}, std::pair{"ny", jammer.ny}}) {
    jam.AtLeast(key, value, 1);
    jam.Require(value <= kMaxArraySide, key, std::to_string(value),
                "must be <= " + std::to_string(kMaxArraySide));
  }
  jam.NonNegative("power_w", jammer.power_w);

  OnGround(root.Nested("user"), "position_m", user.position_m);
  const FieldChecker eve_c = root.Nested("eve");
  OnGround(eve_c, "nominal_position_m", eve.nominal_position_m);
  eve_c.NonNegative("radius_m", eve.radius_m);

  const FieldChecker pl = root.Nested("path_loss");
  pl.Positive("bs_user", path_loss.bs_user);
  pl.Positive("bs_eve", path_loss.bs_eve);
  pl.Positive("jammer_user", path_loss.jammer_user);
  pl.Positive("jammer_eve", path_loss.jammer_eve);

  const FieldChecker m = root.Nested("mission");
  const bool altitude_ok = m.Positive("altitude_m", mission.altitude_m);
  const bool start_ok = FiniteVector(m, "start_m", mission.start_m);
  const bool end_ok = FiniteVector(m, "end_m", mission.end_m);
  for (auto [key, ok, q] : {std::tuple{"start_m", start_ok, mission.start_m},
                            std::tuple{"end_m", end_ok, mission.end_m}}) {
    if (ok && altitude_ok) {
      m.Require(std::abs(q.z() - mission.altitude_m) <= kPlaneTol_m, key, "z = " + FieldChecker::Format(q.z()),
                "must equal mission.altitude_m = " + FieldChecker::Format(mission.altitude_m) +
                    " (the UAV flies at constant altitude H_J)");
    }
  }
  const bool time_ok =
      m.Finite("flight_time_s", mission.flight_time_s) &&
      m.Require(mission.flight_time_s > 0.0, "flight_time_s", FieldChecker::Format(mission.flight_time_s),
                "must be > 0 (the slot length dt = T / N would be zero or negative)");
  const bool slots_ok = m.AtLeast("num_slots", mission.num_slots, 1) &&
                        m.Require(mission.num_slots <= kMaxSlots, "num_slots", std::to_string(mission.num_slots),
                                  "must be <= " + std::to_string(kMaxSlots));
  const bool speed_ok = m.Positive("max_speed_mps", mission.max_speed_mps);
  if (start_ok && end_ok && time_ok && speed_ok && slots_ok) {
    const double distance = (mission.end_m - mission.start_m).norm();
    const double reach = mission.max_speed_mps * mission.flight_time_s;
    m.Require(distance <= reach + kDistanceTol_m, "end_m",
              "|end_m - start_m| = " + FieldChecker::Format(distance) + " m",
              "impossible mission: must be <= max_speed_mps * flight_time_s = " + FieldChecker::Format(reach) +
                  " m");
  }

  propulsion.Check(root.Nested("propulsion"));
  const FieldChecker rot = root.Nested("ma_rotation");
  ma_rotation.Check(rot);
  if (FiniteVector(rot, "initial_angles_rad", initial_angles_rad)) {
    rot.Require(std::abs(initial_angles_rad.x()) <= kHalfPi && std::abs(initial_angles_rad.z()) <= kHalfPi,
                "initial_angles_rad",
                "[" + FieldChecker::Format(initial_angles_rad.x()) + ", " +
                    FieldChecker::Format(initial_angles_rad.y()) + ", " +
                    FieldChecker::Format(initial_angles_rad.z()) + "]",
                "phi_x and phi_z must lie in [-pi/2, pi/2] (paper eq. 13c)");
    rot.Require(initial_angles_rad.y() == 0.0, "initial_angles_rad",
                "phi_y = " + FieldChecker::Format(initial_angles_rad.y()),
                "phi_y must be 0 (the panel turns about X' and Z' only)");
  }
  dynamics.Check(root.Nested("dynamics"));
  environment.Check(root.Nested("environment"));
  return issues;
}

void Scenario::Validate() const { ThrowIfIssues("Scenario", Check()); }

double Scenario::wavelength_m() const { return Wavelength_m(radio.frequency_hz); }
double Scenario::beta0() const { return Beta0(wavelength_m()); }
double Scenario::noise_user_w() const { return DbmToWatts(radio.noise_user_dbm); }
double Scenario::noise_eve_w() const { return DbmToWatts(radio.noise_eve_dbm); }

Scenario PaperScenario() { return Scenario{}; }

}  // namespace uavsec
