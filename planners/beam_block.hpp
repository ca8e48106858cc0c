#pragma once
/// @file
/// The beam block of the alternating optimization (paper Section III-C,
/// eqs. 23-24): with trajectory and panel angles fixed, choose every slot's
/// jamming beam w[n] to raise the SEE by the bound.
///
/// Dinkelbach on the whole mission's ratio: with lambda the current SEE, the
/// parametric problem  max sum_n (r_sec[n](W_n) dt - lambda P_J tr(W_n) dt)
/// decouples into one problem per slot. Each slot's problem is relaxed to
/// W = w w^H >= 0, tr W <= 1 (rank one dropped), its convex parts are
/// linearized at the current beam (SCA, a concave lower bound), and the
/// resulting concave problem is solved through an SDP solver (CSDP, see
/// planners/csdp_sdp.hpp). A rank-one W gives w exactly (principal
/// eigenvector); otherwise Gaussian randomization recovers one.

#include <cstdint>
#include <string>

#include "models/plan.hpp"
#include "models/slot_scorer.hpp"

namespace uavsec {

struct BeamBlockOptions {
  int max_dinkelbach_iterations{10};  ///< outer updates of lambda
  double dinkelbach_tolerance{1e-9};  ///< stop when the SEE gains less than this [bit/Hz/J]
  int max_sca_iterations{10};         ///< linearizations per slot and lambda
  double sca_tolerance{1e-7};         ///< stop a slot when its objective gains less [bit/Hz]
  int randomization_draws{32};        ///< Gaussian draws when W is not rank one
  std::uint64_t seed{1};              ///< of the Gaussian draws (deterministic per slot)
  double rank_one_tolerance{1e-6};    ///< W counts as rank one when lambda_2 <= this * lambda_1

  /// @throws std::invalid_argument naming every bad field.
  void Validate() const;
};

struct BeamBlockReport {
  bool ok{true};              ///< false if any SDP solve failed (that slot kept its beam)
  std::string status;         ///< "ok" or what failed, slot by slot
  int sdp_solves{0};
  int rank_one_exact{0};      ///< slot solutions whose W was rank one
  int randomized{0};          ///< slot solutions recovered by Gaussian randomization
  int dinkelbach_iterations{0};
};

/// Returns `plan` with new beams in rows 1..N (positions and angles are not
/// touched). The result's SEE by the bound is never below the input's: a
/// slot's new beam is kept only if it does not lower the objective.
Plan OptimizeBeams(const SlotScorer& scorer, const Plan& plan, const BeamBlockOptions& options,
                   BeamBlockReport* report = nullptr);

}  // namespace uavsec
