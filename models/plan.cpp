#include "models/plan.hpp"

#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>

namespace uavsec {
namespace {

std::string Num(double v) { return FieldChecker::Format(v); }

std::string Vec(const Eigen::Vector3d& v) { return "(" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + ")"; }

}  // namespace

void PlanTolerances::Check(const FieldChecker& c) const {
  c.NonNegative("position_m", position_m);
  c.NonNegative("time_s", time_s);
  c.NonNegative("angle_box_rad", angle_box_rad);
  c.NonNegative("angle_step_rad", angle_step_rad);
  c.NonNegative("beam_norm", beam_norm);
}

void PlanTolerances::Validate() const { ValidateByCheck("PlanTolerances", *this); }

std::vector<PlanViolation> FindPlanViolations(const World& world, const Plan& plan, const PlanTolerances& tol) {
  const Scenario& s = world.scenario();
  std::vector<PlanViolation> out;
  const int n_slots = s.mission.num_slots;
  const int k = s.num_ma_elements();
  if (plan.num_slots() != n_slots) {
    out.push_back({"shape", 0,
                   "plan has " + std::to_string(plan.rows.size()) + " rows, the scenario needs N + 1 = " +
                       std::to_string(n_slots + 1)});
    return out;
  }
  for (int n = 0; n <= n_slots; ++n) {
    if (plan.rows[n].w.size() != k) {
      out.push_back({"shape", n,
                     "beam has " + std::to_string(plan.rows[n].w.size()) + " entries, the array has nx * ny = " +
                         std::to_string(k)});
    }
  }
  if (!out.empty()) return out;

  for (int n = 0; n <= n_slots; ++n) {
    AppendRowViolations(world, n == 0 ? nullptr : &plan.rows[n - 1], plan.rows[n], n, tol, out);
  }
  return out;
}

void AppendRowViolations(const World& world, const PlanRow* prev, const PlanRow& r, int n, const PlanTolerances& tol,
                         std::vector<PlanViolation>& out) {
  const Scenario& s = world.scenario();
  const int n_slots = s.mission.num_slots;
  const double dt = s.dt_s();
  const double step_limit = s.mission.max_speed_mps * dt;
  const double half_pi = std::numbers::pi / 2.0;
  const double rate_x = s.ma_rotation.omega_x_rad_per_s * dt;
  const double rate_z = s.ma_rotation.omega_z_rad_per_s * dt;
  if (!std::isfinite(r.t_s) || !r.q_m.allFinite() || !r.phi_rad.allFinite() || !(n == 0 || r.w.allFinite())) {
    out.push_back({"finite", n, "every value must be a finite number"});
    return;
  }
  if (std::abs(r.t_s - n * dt) > tol.time_s) {
    out.push_back({"time", n, "t = " + Num(r.t_s) + " s, expected n dt = " + Num(n * dt) + " s"});
  }
  if (std::abs(r.q_m.z() - s.mission.altitude_m) > tol.position_m) {
    out.push_back({"altitude", n, "z = " + Num(r.q_m.z()) + " m, expected H_J = " + Num(s.mission.altitude_m) + " m"});
  }
  if (std::abs(r.phi_rad.x()) > half_pi + tol.angle_box_rad) {
    out.push_back({"angle_range", n, "phi_x = " + Num(r.phi_rad.x()) + " rad outside [-pi/2, pi/2]"});
  }
  if (std::abs(r.phi_rad.z()) > half_pi + tol.angle_box_rad) {
    out.push_back({"angle_range", n, "phi_z = " + Num(r.phi_rad.z()) + " rad outside [-pi/2, pi/2]"});
  }
  if (std::abs(r.phi_rad.y()) > tol.angle_box_rad) {
    out.push_back({"phi_y", n, "phi_y = " + Num(r.phi_rad.y()) + " rad, must be 0 (rotation about X' and Z' only)"});
  }
  if (prev == nullptr) {
    if ((r.q_m - s.mission.start_m).norm() > tol.position_m) {
      out.push_back({"endpoint", 0, "q[0] = " + Vec(r.q_m) + " m, expected q_I = " + Vec(s.mission.start_m) + " m"});
    }
    if (std::abs(r.phi_rad.x() - s.initial_angles_rad.x()) > tol.angle_box_rad ||
        std::abs(r.phi_rad.z() - s.initial_angles_rad.z()) > tol.angle_box_rad) {
      out.push_back({"initial_angles", 0,
                     "phi[0] = " + Vec(r.phi_rad) + " rad, expected the scenario's initial orientation " +
                         Vec(s.initial_angles_rad)});
    }
    return;
  }
  const double step = (r.q_m - prev->q_m).norm();
  if (step > step_limit + tol.position_m) {
    out.push_back({"speed", n, "|q[" + std::to_string(n) + "] - q[" + std::to_string(n - 1) + "]| = " + Num(step) +
                                   " m > V_max dt = " + Num(step_limit) + " m"});
  }
  const double dx = std::abs(r.phi_rad.x() - prev->phi_rad.x());
  const double dz = std::abs(r.phi_rad.z() - prev->phi_rad.z());
  if (dx > rate_x + tol.angle_step_rad) {
    out.push_back({"angle_rate", n, "|dphi_x| = " + Num(dx) + " rad > omega_x dt = " + Num(rate_x) + " rad"});
  }
  if (dz > rate_z + tol.angle_step_rad) {
    out.push_back({"angle_rate", n, "|dphi_z| = " + Num(dz) + " rad > omega_z dt = " + Num(rate_z) + " rad"});
  }
  const double norm = r.w.norm();
  if (norm > 1.0 + tol.beam_norm) {
    out.push_back({"beam_norm", n, "|w| = " + Num(norm) + " > 1"});
  }
  if (n == n_slots && (r.q_m - s.mission.end_m).norm() > tol.position_m) {
    out.push_back({"endpoint", n, "q[N] = " + Vec(r.q_m) + " m, expected q_F = " + Vec(s.mission.end_m) + " m"});
  }
  if (const std::optional<PathCollision> c = FirstPathCollision(world, {prev->q_m, r.q_m})) {
    out.push_back({"collision", n,
                   "q[" + std::to_string(n - 1) + "] -> q[" + std::to_string(n) + "] comes within safety_radius_m = " +
                       Num(s.environment.safety_radius_m) + " m of an obstacle at " + Vec(c->point_m) + " m"});
  }
}

std::optional<PathCollision> FirstPathCollision(const World& world, const std::vector<Eigen::Vector3d>& path_m) {
  const Environment* env = world.environment();
  if (!env) return std::nullopt;
  const Scenario& s = world.scenario();
  for (std::size_t i = 0; i + 1 < path_m.size(); ++i) {
    Eigen::Vector3d first;
    if (env->SegmentCollision(path_m[i], path_m[i + 1], s.environment.safety_radius_m, &first)) {
      return PathCollision{static_cast<int>(i), first};
    }
  }
  return std::nullopt;
}

std::string FormatViolations(const std::vector<PlanViolation>& violations) {
  std::ostringstream os;
  for (const PlanViolation& v : violations) os << "row " << v.row << ": " << v.constraint << ": " << v.detail << '\n';
  return os.str();
}

}  // namespace uavsec
