#pragma once
/// @file
/// Free-space line-of-sight channel: wavelength, reference gain, path loss,
/// noise power and the world-to-array direction (paper eqs. 2 and 4).

#include <Eigen/Core>

namespace uavsec {

inline constexpr double kSpeedOfLight_mps = 299792458.0;

/// lambda = c / f. @param frequency_hz > 0.
double Wavelength_m(double frequency_hz);

/// Reference power gain at 1 m, beta0 = (lambda / (4 pi))^2 (dimensionless).
double Beta0(double wavelength_m);

/// Large-scale power gain beta(d) = beta0 d^(-alpha) (paper eq. 4), d the
/// 3-D distance in metres. Valid for d > 0 (the far field of these
/// geometries; there is no near-field clamp). @param alpha > 0.
double PathGain(double beta0, double distance_m, double alpha);

/// sigma^2 = 10^((dBm - 30) / 10) watts.
double DbmToWatts(double power_dbm);

/// Unit direction from p_WT (transmitter) to p_WR (receiver) expressed in the
/// array frame A: u = R_WA^T (p_WR - p_WT) / |p_WR - p_WT| (paper eq. 2 read
/// as "world direction in array coordinates"; conventions). The points must
/// differ.
Eigen::Vector3d DirectionInArray(const Eigen::Matrix3d& R_WA, const Eigen::Vector3d& p_WT,
                                 const Eigen::Vector3d& p_WR);

}  // namespace uavsec
