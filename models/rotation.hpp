#pragma once
/// @file
/// Rotations and the orientation of the UAV's movable-antenna (MA) panel.
///
/// Frames: W is the world frame (x east, y north, z up); A is the array's
/// local frame (X', Y', Z'), whose Z' is the panel normal (boresight).
/// R_WA maps A coordinates to W coordinates; its columns are X', Y', Z'
/// expressed in W. See docs/model.md, "Frames".

#include <Eigen/Core>

namespace uavsec {

/// Standard right-handed rotation about x by `angle_rad`.
Eigen::Matrix3d RotX(double angle_rad);
/// Standard right-handed rotation about y by `angle_rad`.
Eigen::Matrix3d RotY(double angle_rad);
/// Standard right-handed rotation about z by `angle_rad`.
Eigen::Matrix3d RotZ(double angle_rad);

/// The array orientation U(phi) of paper eq. 1:
/// R_WA = Rz(phi_z) Ry(phi_y) Rx(phi_x) diag(1, -1, -1).
/// At phi = 0 the panel faces straight down (Z' = -z, Y' = -y).
/// @param phi_rad (phi_x, phi_y, phi_z) in radians; any finite values.
Eigen::Matrix3d ArrayOrientation(const Eigen::Vector3d& phi_rad);

/// Angles (phi_x, 0, phi_z) that point the boresight R_WA e_z exactly along
/// the unit direction `d_W`, which must lie in the closed lower hemisphere
/// (d_z <= 0). With s = sign(d_y) (+1 when d_y = 0):
/// phi_x = atan2(s |d_xy|, -d_z), phi_z = atan2(-s d_x, s d_y);
/// both results lie in [-pi/2, pi/2]. Used by the eve-oriented baseline.
/// @throws std::logic_error (a caller's bug) if d_W is not a unit vector or points up.
Eigen::Vector3d BoresightAngles(const Eigen::Vector3d& d_W);

}  // namespace uavsec
