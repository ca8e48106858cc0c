#pragma once
/// @file
/// Shared by the tests of the worst case over the eve disk (the search and
/// its certificate): random beams and a brute-force grid maximum.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Core>

#include "models/slot_scorer.hpp"

namespace uavsec::testing {

/// A unit-norm beam of k entries with i.i.d. complex Gaussian entries.
inline Eigen::VectorXcd RandomBeam(int k, std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::VectorXcd w(k);
  for (auto& x : w) x = {g(rng), g(rng)};
  return w / w.norm();
}

/// Largest rate over a square grid of step h clipped to the disk, plus (if
/// `with_circle`) the boundary circle at the same spacing.
inline double GridMax(const SlotScorer& scorer, const SlotState& slot, double h, bool with_circle = true) {
  constexpr double kPi = std::numbers::pi;
  const Scenario& s = scorer.scenario();
  const double cx = s.eve.nominal_position_m.x(), cy = s.eve.nominal_position_m.y(), r = s.eve.radius_m;
  double best = 0.0;
  for (double dx = -r; dx <= r; dx += h) {
    for (double dy = -r; dy <= r; dy += h) {
      if (dx * dx + dy * dy <= r * r) best = std::max(best, scorer.EveRate_bps_per_hz(slot, cx + dx, cy + dy));
    }
  }
  const int m = with_circle ? static_cast<int>(2 * kPi * r / h) : 0;
  for (int k = 0; k < m; ++k) {
    best = std::max(best, scorer.EveRate_bps_per_hz(slot, cx + r * std::cos(2 * kPi * k / m),
                                                     cy + r * std::sin(2 * kPi * k / m)));
  }
  return best;
}

}  // namespace uavsec::testing
