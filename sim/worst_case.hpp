#pragma once
/// @file
/// The true worst-case eve rate of a slot: max over the uncertainty disk
/// Theta = {(x, y, 0) : |(x, y) - qe~| <= eps} of log2(1 + gamma_e), with true
/// distances and array responses (paper eq. 7's max, not the bound of eq. 8).
///
/// gamma_e is smooth except near exact zeros of the jamming array gain
/// g_Je^H w_J, where jamming vanishes and the rate has a needle-like peak
/// only centimetres wide. A plain grid misses those, so the search
///   1. samples a square grid whose step keeps the array phase change between
///      neighbours below `phase_step_rad`, and the boundary circle;
///   2. finds every zero of the jamming gain near the disk: grid cells whose
///      corner values of g_Je^H w_J wind around the origin, plus grid-local
///      minima of |g_Je^H w_J|, each polished by Newton's method;
///   3. refines the best grid maxima, circle maxima and zeros by a projected
///      compass search down to `tolerance_m`.
/// See docs/model.md, "Worst case over the eve disk".

#include <vector>

#include <Eigen/Core>

#include "sim/slot_scorer.hpp"

namespace uavsec {

struct WorstCaseOptions {
  double phase_step_rad{1.0};     ///< max array phase change between grid neighbours
  int min_points_per_radius{8};   ///< grid step <= eps / this
  int max_points_per_radius{400}; ///< grid step >= eps / this (bounds the cost)
  int refine_count{4};            ///< grid and circle maxima refined (each)
  double tolerance_m{1e-7};       ///< compass search stops below this step

  /// @throws std::invalid_argument naming the field.
  void Validate() const;
};

struct WorstCaseResult {
  double sinr{0.0};
  double rate_bps_per_hz{0.0};
  Eigen::Vector2d position_m{Eigen::Vector2d::Zero()};  ///< where the worst eve stands (z = 0)
  int evaluations{0};        ///< gamma_e evaluations spent
  int jamming_zeros{0};      ///< zeros of g_Je^H w_J found in or next to the disk
};

/// Reusable search. Holds a workspace, so one instance per thread; the
/// SlotScorer it refers to must outlive it.
class WorstCaseSearch {
 public:
  WorstCaseSearch(const SlotScorer& scorer, WorstCaseOptions options = {});

  WorstCaseResult Find(const SlotState& slot);

 private:
  struct Point {
    double x, y;
  };
  void Refine(const SlotState& slot, Point start, double step_m, WorstCaseResult& best);
  bool NewtonZero(const SlotState& slot, Point start, double limit_m, Point& zero);
  Point ProjectToDisk(Point p) const;

  const SlotScorer& scorer_;
  WorstCaseOptions options_;
  Eigen::Vector2d center_;
  double radius_m_;
  // Workspace reused across slots.
  std::vector<double> sinr_;
  std::vector<std::complex<double>> gain_;
  std::vector<char> inside_;
  std::vector<int> order_;
  std::vector<std::pair<double, double>> circle_;
  std::vector<Point> zeros_;  // (angle, sinr) on the boundary
};

}  // namespace uavsec
