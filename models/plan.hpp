#pragma once
/// @file
/// A mission plan: the UAV state at the slot boundaries n = 0..N, and the
/// plan's feasibility rules (paper eqs. 13a-13d plus the conventions'
/// tolerances). Plan-file I/O lives in sim/io/plan_csv.hpp.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "models/validation.hpp"
#include "models/scenario.hpp"
#include "models/world.hpp"

namespace uavsec {

/// State at the end of slot n (row n of the plan file). Row 0 is the start;
/// its beam is ignored.
struct PlanRow {
  double t_s{0.0};
  Eigen::Vector3d q_m{Eigen::Vector3d::Zero()};      ///< q_J[n], world frame
  Eigen::Vector3d phi_rad{Eigen::Vector3d::Zero()};  ///< (phi_x, phi_y, phi_z)
  Eigen::VectorXcd w;                                ///< w_J[n], K = nx * ny entries
};

struct Plan {
  std::vector<PlanRow> rows;  ///< rows[0..N]
  int num_slots() const { return static_cast<int>(rows.size()) - 1; }
};

/// Tolerances of the conventions' "A valid plan".
struct PlanTolerances {
  double position_m{1e-6};  ///< endpoints, altitude, step length
  double time_s{1e-6};      ///< t = n dt
  double angle_box_rad{1e-12};
  double angle_step_rad{1e-9};
  double beam_norm{1e-9};

  /// @throws std::invalid_argument unless every tolerance is finite and >= 0
  /// (a NaN tolerance would make every plan valid).
  /// The rules, for Validate() and for a struct that nests this one.
  void Check(const FieldChecker& c) const;
  void Validate() const;
};

/// One broken constraint of one row.
struct PlanViolation {
  std::string constraint;  ///< "endpoint", "speed", "altitude", "angle_range", "angle_rate", "beam_norm", "time", "shape", "initial_angles", "phi_y", "finite", "collision"
  int row{0};              ///< plan row n (0..N)
  std::string detail;      ///< value and limit, human readable
};

/// Every violated constraint of `plan` in `world` (its scenario's rules, its
/// map's obstacles), in row order; empty when the plan is valid. A plan of
/// the wrong shape (row count, beam size) yields "shape" violations only,
/// since nothing else can be checked.
std::vector<PlanViolation> FindPlanViolations(const World& world, const Plan& plan,
                                              const PlanTolerances& tol = {});

/// The violations of row n alone given the row before it (nullptr for row
/// 0), appended to `out`: what FindPlanViolations checks per row, for
/// callers that build a plan slot by slot (the engine).
void AppendRowViolations(const World& world, const PlanRow* previous, const PlanRow& row, int n,
                         const PlanTolerances& tol, std::vector<PlanViolation>& out);

/// "row 3: speed: |q[3] - q[2]| = 15.2 m > V_max dt = 15 m" lines.
std::string FormatViolations(const std::vector<PlanViolation>& violations);

/// Where a path first comes within the scenario's safety radius of an obstacle.
struct PathCollision {
  int segment{0};                                    ///< path_m[segment] -> path_m[segment + 1]
  Eigen::Vector3d point_m{Eigen::Vector3d::Zero()};  ///< the first colliding point along it
};

/// Checks the polyline `path_m` segment by segment against the world's map
/// (Environment::SegmentCollision with the scenario's
/// environment.safety_radius_m); nullopt over open ground or when clear.
/// Plan rows are checked this way between consecutive waypoints
/// ("collision" violations), the engine's flown path between its samples.
std::optional<PathCollision> FirstPathCollision(const World& world, const std::vector<Eigen::Vector3d>& path_m);

}  // namespace uavsec
