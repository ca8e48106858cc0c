#include "models/channel.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

namespace uavsec {

double Wavelength_m(double frequency_hz) { return kSpeedOfLight_mps / frequency_hz; }

double Beta0(double wavelength_m) {
  const double r = wavelength_m / (4.0 * std::numbers::pi);
  return r * r;
}

double PathGain(double beta0, double distance_m, double alpha) {
  return beta0 * std::pow(distance_m, -alpha);
}

double DbmToWatts(double power_dbm) { return std::pow(10.0, (power_dbm - 30.0) / 10.0); }

Eigen::Vector3d DirectionInArray(const Eigen::Matrix3d& R_WA, const Eigen::Vector3d& p_WT,
                                 const Eigen::Vector3d& p_WR) {
  return R_WA.transpose() * (p_WR - p_WT).normalized();
}

}  // namespace uavsec
