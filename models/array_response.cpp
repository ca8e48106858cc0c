#include "models/array_response.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace uavsec {

UniformPlanarArray::UniformPlanarArray(int nx, int ny) : nx_(nx), ny_(ny) {
  if (nx < 1 || ny < 1) {
    throw std::invalid_argument("UniformPlanarArray: nx = " + std::to_string(nx) +
                                ", ny = " + std::to_string(ny) + ". Violated constraint: nx >= 1 and ny >= 1");
  }
}

Eigen::Vector3d UniformPlanarArray::ElementPosition_m(int k, double wavelength_m) const {
  const int a = k / ny_, b = k % ny_;
  return {a * wavelength_m / 2.0, b * wavelength_m / 2.0, 0.0};
}

Eigen::VectorXcd UniformPlanarArray::Response(double u_x, double u_y) const {
  Eigen::VectorXcd g(size());
  for (int a = 0; a < nx_; ++a) {
    for (int b = 0; b < ny_; ++b) {
      g[a * ny_ + b] = std::polar(1.0, std::numbers::pi * (a * u_x + b * u_y));
    }
  }
  return g;
}

std::complex<double> UniformPlanarArray::Gain(double u_x, double u_y,
                                              const std::complex<double>* w) const {
  // conj(g_k) = conj(e_x)^a conj(e_y)^b; powers by recurrence instead of one
  // exp per element (nx + ny complex products instead of nx * ny exps).
  const std::complex<double> step_x = std::polar(1.0, -std::numbers::pi * u_x);
  const std::complex<double> step_y = std::polar(1.0, -std::numbers::pi * u_y);
  std::complex<double> sum{0.0, 0.0};
  std::complex<double> phase_x{1.0, 0.0};
  for (int a = 0; a < nx_; ++a) {
    const std::complex<double>* row = w + a * ny_;
    // Horner in conj(e_y): sum_b row[b] conj(e_y)^b.
    std::complex<double> row_sum = row[ny_ - 1];
    for (int b = ny_ - 2; b >= 0; --b) row_sum = row_sum * step_y + row[b];
    sum += phase_x * row_sum;
    phase_x *= step_x;
  }
  return sum;
}

Eigen::VectorXcd MrtBeam(const Eigen::VectorXcd& g) {
  const double norm = g.norm();
  if (!(norm > 0.0)) throw std::invalid_argument("MrtBeam: response has zero norm");
  return g / norm;
}

}  // namespace uavsec
