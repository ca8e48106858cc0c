#pragma once
/// @file
/// Carrying a jamming beam along when the UAV moves or the panel turns.
///
/// The beam block's beams null the user: |g_user^H w| is ~1e-3 of its
/// maximum, and the user's jamming-to-noise factor is ~1e6, so a raw vector
/// w held fixed while q or phi change by a few metres or hundredths of a
/// radian loses the null and the user's rate (measured: with raw beams held,
/// the trajectory and angle blocks find no ascent step on the paper
/// scenario). Transport keeps the beam's coordinates in the slot's own basis
/// instead:
///   e_u = g_user / |g_user|,  e_e = (g_eve - (e_u^H g_eve) e_u) / |...|,
///   w = c_u e_u + c_e e_e + w_perp,
/// and rebuilds w from (c_u, c_e) in the basis of the new geometry; w_perp
/// (outside the span, zero for the beam block's beams) is kept as is. So
/// |g_user^H w| = |g_user| |c_u| does not change at all, |w| changes only
/// through w_perp, and the blocks that move q or phi compare like with like.

#include <Eigen/Core>
#include <complex>
#include <vector>

#include "models/plan.hpp"
#include "models/slot_scorer.hpp"

namespace uavsec {

/// A row's beam in its own slot's basis (c_u, c_e, w_perp above), computed
/// once so that a caller who tries many geometries for one row (the angle
/// block's differences and line search) does not rebuild the old basis for
/// each: At() gives exactly what TransportBeam gives, to the bit.
class BeamCoordinates {
 public:
  BeamCoordinates(const SlotScorer& scorer, const PlanRow& from);
  /// The beam re-expressed for a UAV at q_to_m with the panel at phi_to_rad.
  Eigen::VectorXcd At(const SlotScorer& scorer, const Eigen::Vector3d& q_to_m,
                      const Eigen::Vector3d& phi_to_rad) const;

 private:
  Eigen::VectorXcd w_;     // the row's beam, returned when there is nothing to transport
  bool movable_{false};    // w != 0 and the row's basis exists
  std::complex<double> c_u_, c_e_;
  Eigen::VectorXcd perp_;  // w - c_u e_u - c_e e_e
};

/// The beam of `from` re-expressed for a UAV at q_to_m with the panel at
/// phi_to_rad; |result| <= |from.w| (rescaled if w_perp would make it longer).
/// With g_eve parallel to g_user (no second direction) the beam is returned unchanged.
Eigen::VectorXcd TransportBeam(const SlotScorer& scorer, const PlanRow& from, const Eigen::Vector3d& q_to_m,
                               const Eigen::Vector3d& phi_to_rad);

/// Rows 1..N of `to` get the beams of `from` transported to their q and phi.
/// @throws std::logic_error if the plans differ in length (a bug).
void TransportBeams(const SlotScorer& scorer, const Plan& from, Plan& to);

/// The BeamCoordinates of every row of `plan` (row 0's included, so that
/// index n is row n).
std::vector<BeamCoordinates> BeamCoordinatesOf(const SlotScorer& scorer, const Plan& plan);

/// TransportBeams from a plan whose rows' coordinates are `from`
/// (BeamCoordinatesOf it): the same beams, without rebuilding the old bases.
/// @throws std::logic_error if `from` and `to` differ in length (a bug).
void TransportBeams(const SlotScorer& scorer, const std::vector<BeamCoordinates>& from, Plan& to);

}  // namespace uavsec
