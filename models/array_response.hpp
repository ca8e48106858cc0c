#pragma once
/// @file
/// Uniform planar arrays with half-wavelength spacing: the UAV's MA panel
/// (nx x ny) and, as the special case ny = 1, the base station's ULA.

#include <complex>

#include <Eigen/Core>

namespace uavsec {

/// An nx x ny uniform planar array with lambda/2 spacing in its own frame.
/// Element (a, b), 0-based, sits at p_k = [a lambda/2, b lambda/2, 0] with
/// index k = a * ny + b (conventions; paper eq. 3 uses 1-based a, b).
///
/// Because the spacing is exactly lambda/2, the phase (2 pi / lambda) u . p_k
/// is pi (a u_x + b u_y): the response does not depend on lambda and factors
/// into a row and a column part, which Gain() exploits.
///
/// Thread safety: immutable after construction; all methods are const and
/// safe to call concurrently.
class UniformPlanarArray {
 public:
  /// @throws std::logic_error (a caller's bug: scenarios are validated) unless nx >= 1 and ny >= 1.
  UniformPlanarArray(int nx, int ny);

  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int size() const { return nx_ * ny_; }

  /// Element position in array coordinates, in metres, for wavelength lambda.
  Eigen::Vector3d ElementPosition_m(int k, double wavelength_m) const;

  /// Array response g(u) with g_k = exp(j pi (a u_x + b u_y)) (paper eq. 3)
  /// for the unit direction u given in the array's frame. Only u_x and u_y
  /// enter; u_z is ignored.
  Eigen::VectorXcd Response(double u_x, double u_y) const;

  /// g(u)^H w = sum_k conj(g_k) w_k without allocating: the value the
  /// channel h = sqrt(beta) g turns into h^H w = sqrt(beta) g^H w.
  /// @param w pointer to size() coefficients (k = a * ny + b).
  std::complex<double> Gain(double u_x, double u_y, const std::complex<double>* w) const;

  /// Gain() and its first and second derivatives in (u_x, u_y): what a
  /// Newton search over eve positions needs (models/slot_scorer.hpp's
  /// EveSinrJet). d g / d u_x = sum_k conj(g_k) w_k (-j pi a), and so on.
  struct GainJet {
    std::complex<double> g;       ///< Gain(u_x, u_y, w)
    std::complex<double> g_x, g_y;  ///< d/du_x, d/du_y
    std::complex<double> g_xx, g_xy, g_yy;  ///< second derivatives
  };
  GainJet GainWithDerivatives(double u_x, double u_y, const std::complex<double>* w) const;

 private:
  int nx_;
  int ny_;
};

/// Maximum-ratio transmission toward a receiver with response g:
/// w = g / |g|, so |g^H w|^2 = |g|^2 = size() (conventions, "Base station").
Eigen::VectorXcd MrtBeam(const Eigen::VectorXcd& g);

}  // namespace uavsec
