#pragma once
/// @file
/// A proven upper bound of a slot's worst-case eve rate, max over the disk
/// Theta of log2(1 + gamma_e): branch and bound over square cells of the
/// disk. WorstCaseSearch (models/worst_case.hpp) finds a point; this proves
/// that no point of the disk does more than `gap` better.
///
/// Over a cell C (clipped to the disk's extent) gamma_e = S / (J + sigma^2)
/// is bounded by bounding each factor separately:
///   S <= P_B beta0 d_B,min^-alpha |a_B^H w_B|max^2 F_B,max,
///   J >= P_J beta0 d_J,max^-alpha |g_J^H w_J|min^2 F_J,min,
/// - d_min, d_max: the exact nearest and farthest distance of the node to
///   the rectangle (ground points);
/// - the BS ULA's gain depends on u_x = dx / d alone, which is monotone in
///   dx and in |dy|, so its exact range over C is attained at corners; then
///   |AF(u)| <= |AF(u_mid)| + L_B |u - u_mid| with the Lipschitz constant
///   L_B = pi sum_n |w_B,n| |n - (N-1)/2| (phases centred: |AF| does not
///   change under a common phase, and centring halves L);
/// - the MA's gain: the unit direction u = (p - q_J) / |p - q_J| moves by at
///   most |p - c| / d_J,min over C (the map p -> p / |p| has Lipschitz
///   constant 1 / min |p| on a convex set), and |g^H w| changes by at most
///   L_J |du| with L_J = pi sum_ab |w_ab| |(a - a0, b - b0)|, centred;
/// - the map's power factors: F_B,max = 1; F_J,min = 1 where the hull of
///   the UAV and C meets no occupied voxel (Environment::HullClear), else
///   the smallest factor a link can have (MinLinkPowerFactor). So in a city
///   the bound is valid but, in cells that a shadow's edge crosses, pairs
///   the BS's clear factor with the UAV's blocked one; where both edges run
///   along the same wall no split separates them and the slot ends
///   uncertified (docs/results.md measures how often).
/// The bound is multiplied by (1 + 1e-12) against rounding. Cells are split
/// in four, best (highest bound) first; a cell whose bound is below the best
/// point found is dropped. When the highest remaining bound is within `gap`
/// of the best point the slot is certified. A work budget caps the cells;
/// past it the highest remaining bound is still a proven bound, but wider
/// than the gap, and the result says so (certified = false).

#include <string>

#include <Eigen/Core>

#include "models/slot_scorer.hpp"
#include "models/worst_case.hpp"

namespace uavsec {

struct CertificateOptions {
  double gap_bps_per_hz{1e-3};      ///< certified when bound - best point <= this
  long max_cells{200'000};          ///< work budget: cells bounded per slot (~0.1 s)
  int initial_cells_per_side{16};   ///< the disk's bounding square is first cut into n x n cells

  void Check(const FieldChecker& c) const;
  /// @throws std::invalid_argument naming every bad field.
  void Validate() const;
};

struct CertifiedWorstCase {
  double upper_bound_bps_per_hz{0.0};  ///< proven: no eve in the disk gets more
  double best_found_bps_per_hz{0.0};   ///< attained at best_position_m (a lower bound of the max)
  Eigen::Vector2d best_position_m{Eigen::Vector2d::Zero()};
  long cells{0};                       ///< cells bounded
  bool certified{false};               ///< upper - best <= gap; false: the budget ran out first
  double gap_bps_per_hz() const { return upper_bound_bps_per_hz - best_found_bps_per_hz; }
};

/// Thread safety: Certify is const and keeps its work in locals, so one
/// object serves many threads. The SlotScorer must outlive it.
class WorstCaseCertifier {
 public:
  /// @throws std::invalid_argument for invalid options.
  explicit WorstCaseCertifier(const SlotScorer& scorer, CertificateOptions options = {});

  /// @param hint a point already known (the search's result), to start the
  ///   best point from; null to start from the cells' own points.
  CertifiedWorstCase Certify(const SlotState& slot, const WorstCaseResult* hint = nullptr) const;

  const CertificateOptions& options() const { return options_; }

 private:
  const SlotScorer& scorer_;
  CertificateOptions options_;
  double bs_lipschitz_{0.0};  // L_B of the (fixed) BS beam
  double bs_abs_sum_{0.0};    // sum_n |w_B,n|: the largest |a_B^H w_B| can be
};

}  // namespace uavsec
