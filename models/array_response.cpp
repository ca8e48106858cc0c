#include "models/array_response.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace uavsec {
namespace {

// exp(j angle) with one sincos call: std::polar calls cos and sin
// separately, which is a third of the cost of Gain() on the hot path.
std::complex<double> UnitPhasor(double angle) {
  double s, c;
  ::sincos(angle, &s, &c);
  return {c, s};
}

}  // namespace

UniformPlanarArray::UniformPlanarArray(int nx, int ny) : nx_(nx), ny_(ny) {
  if (nx < 1 || ny < 1) {
    throw std::logic_error("UniformPlanarArray: nx = " + std::to_string(nx) +
                                ", ny = " + std::to_string(ny) + ". Violated constraint: nx >= 1 and ny >= 1");
  }
}

Eigen::Vector3d UniformPlanarArray::ElementPosition_m(int k, double wavelength_m) const {
  const int a = k / ny_, b = k % ny_;
  return {a * wavelength_m / 2.0, b * wavelength_m / 2.0, 0.0};
}

Eigen::VectorXcd UniformPlanarArray::Response(double u_x, double u_y) const {
  // g_k = e_x^a e_y^b: two sincos and products (as in Gain) instead of one
  // sincos per element, which made Response the angle block's main cost.
  // The recurrence's rounding grows with a + b: ~1e-15 for 16 x 16.
  const std::complex<double> ex = UnitPhasor(std::numbers::pi * u_x);
  const std::complex<double> ey = UnitPhasor(std::numbers::pi * u_y);
  const double exr = ex.real(), exi = ex.imag(), eyr = ey.real(), eyi = ey.imag();
  Eigen::VectorXcd g(size());
  double px_r = 1.0, px_i = 0.0;  // e_x^a
  for (int a = 0; a < nx_; ++a) {
    double r = px_r, i = px_i;  // e_x^a e_y^b
    for (int b = 0; b < ny_; ++b) {
      g[a * ny_ + b] = {r, i};
      const double nr = r * eyr - i * eyi;
      i = r * eyi + i * eyr;
      r = nr;
    }
    const double nr = px_r * exr - px_i * exi;
    px_i = px_r * exi + px_i * exr;
    px_r = nr;
  }
  return g;
}

std::complex<double> UniformPlanarArray::Gain(double u_x, double u_y,
                                              const std::complex<double>* w) const {
  // conj(g_k) = conj(e_x)^a conj(e_y)^b; powers by recurrence instead of one
  // exp per element (2 sincos instead of nx * ny). Complex products are
  // written out in reals: std::complex's operator* carries the C99 inf/nan
  // recovery path, which made it half of this function's cost.
  const std::complex<double> ex = UnitPhasor(-std::numbers::pi * u_x);
  const std::complex<double> ey = UnitPhasor(-std::numbers::pi * u_y);
  const double exr = ex.real(), exi = ex.imag(), eyr = ey.real(), eyi = ey.imag();
  double sum_r = 0.0, sum_i = 0.0;
  double px_r = 1.0, px_i = 0.0;  // conj(e_x)^a
  for (int a = 0; a < nx_; ++a) {
    const std::complex<double>* row = w + a * ny_;
    // Horner in conj(e_y): sum_b row[b] conj(e_y)^b.
    double rr = row[ny_ - 1].real(), ri = row[ny_ - 1].imag();
    for (int b = ny_ - 2; b >= 0; --b) {
      const double tr = rr * eyr - ri * eyi + row[b].real();
      ri = rr * eyi + ri * eyr + row[b].imag();
      rr = tr;
    }
    sum_r += px_r * rr - px_i * ri;
    sum_i += px_r * ri + px_i * rr;
    const double nr = px_r * exr - px_i * exi;
    px_i = px_r * exi + px_i * exr;
    px_r = nr;
  }
  return {sum_r, sum_i};
}

Eigen::VectorXcd MrtBeam(const Eigen::VectorXcd& g) {
  const double norm = g.norm();
  if (!(norm > 0.0)) throw std::logic_error("MrtBeam: response has zero norm");
  return g / norm;
}

}  // namespace uavsec
