#include "models/rotation.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace uavsec {

Eigen::Matrix3d RotX(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}

Eigen::Matrix3d RotY(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}

Eigen::Matrix3d RotZ(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}

Eigen::Matrix3d ArrayOrientation(const Eigen::Vector3d& phi_rad) {
  // The panel is mounted under the UAV: local Z' points down, Y' is inverted.
  const Eigen::Vector3d mount(1.0, -1.0, -1.0);
  return RotZ(phi_rad.z()) * RotY(phi_rad.y()) * RotX(phi_rad.x()) * mount.asDiagonal();
}

Eigen::Vector3d BoresightAngles(const Eigen::Vector3d& d_W) {
  if (!d_W.allFinite() || std::abs(d_W.norm() - 1.0) > 1e-9 || d_W.z() > 1e-12) {
    std::ostringstream msg;
    msg << "BoresightAngles: direction (" << d_W.transpose()
        << ") must be a unit vector in the lower hemisphere (z <= 0)";
    throw std::logic_error(msg.str());
  }
  const double s = d_W.y() >= 0.0 ? 1.0 : -1.0;
  const double rho = std::hypot(d_W.x(), d_W.y());
  // "+ 0.0" turns a -0 into +0: with d_y = -0, atan2(., -0) would give
  // +-pi (straight down) or flip the branch; +0 keeps phi_z in [-pi/2, pi/2]
  // and returns phi_z = 0 straight down, where any phi_z would do.
  return {std::atan2(s * rho, -d_W.z()), 0.0, std::atan2(-s * d_W.x(), s * d_W.y() + 0.0)};
}

}  // namespace uavsec
