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

UniformPlanarArray::GainJet UniformPlanarArray::GainWithDerivatives(double u_x, double u_y,
                                                                   const std::complex<double>* w) const {
  // The sums S_mn = sum_{a,b} a^m b^n conj(e_x)^a conj(e_y)^b w_ab for
  // m + n <= 2 (each d/du_x brings down -j pi a, each d/du_y -j pi b), with
  // the powers by recurrence as in Gain, and the products in reals for the
  // same reason. A ULA (ny = 1, the BS) never uses e_y.
  const std::complex<double> ex = UnitPhasor(-std::numbers::pi * u_x);
  const std::complex<double> ey = ny_ > 1 ? UnitPhasor(-std::numbers::pi * u_y) : std::complex<double>(1.0, 0.0);
  const double exr = ex.real(), exi = ex.imag(), eyr = ey.real(), eyi = ey.imag();
  double s00r = 0, s00i = 0, s10r = 0, s10i = 0, s20r = 0, s20i = 0;
  double s01r = 0, s01i = 0, s11r = 0, s11i = 0, s02r = 0, s02i = 0;
  double px_r = 1.0, px_i = 0.0;  // conj(e_x)^a
  for (int a = 0; a < nx_; ++a) {
    const std::complex<double>* row = w + a * ny_;
    // sum_b b^n conj(e_y)^b w_ab for n = 0, 1, 2
    double r0r = 0, r0i = 0, r1r = 0, r1i = 0, r2r = 0, r2i = 0;
    double py_r = 1.0, py_i = 0.0;
    for (int b = 0; b < ny_; ++b) {
      const double tr = py_r * row[b].real() - py_i * row[b].imag();
      const double ti = py_r * row[b].imag() + py_i * row[b].real();
      const double db = b;
      r0r += tr;
      r0i += ti;
      r1r += db * tr;
      r1i += db * ti;
      r2r += db * db * tr;
      r2i += db * db * ti;
      const double nr = py_r * eyr - py_i * eyi;
      py_i = py_r * eyi + py_i * eyr;
      py_r = nr;
    }
    const double da = a;
    const double t0r = px_r * r0r - px_i * r0i, t0i = px_r * r0i + px_i * r0r;
    const double t1r = px_r * r1r - px_i * r1i, t1i = px_r * r1i + px_i * r1r;
    s00r += t0r;
    s00i += t0i;
    s10r += da * t0r;
    s10i += da * t0i;
    s20r += da * da * t0r;
    s20i += da * da * t0i;
    s01r += t1r;
    s01i += t1i;
    s11r += da * t1r;
    s11i += da * t1i;
    s02r += px_r * r2r - px_i * r2i;
    s02i += px_r * r2i + px_i * r2r;
    const double nr = px_r * exr - px_i * exi;
    px_i = px_r * exi + px_i * exr;
    px_r = nr;
  }
  constexpr double kPi = std::numbers::pi;
  // -j pi (re + j im) = pi im - j pi re
  return {{s00r, s00i},
          {kPi * s10i, -kPi * s10r},
          {kPi * s01i, -kPi * s01r},
          {-kPi * kPi * s20r, -kPi * kPi * s20i},
          {-kPi * kPi * s11r, -kPi * kPi * s11i},
          {-kPi * kPi * s02r, -kPi * kPi * s02i}};
}

Eigen::VectorXcd MrtBeam(const Eigen::VectorXcd& g) {
  const double norm = g.norm();
  if (!(norm > 0.0)) throw std::logic_error("MrtBeam: response has zero norm");
  return g / norm;
}

}  // namespace uavsec
