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
/// planners/solvers/csdp_sdp.hpp). A rank-one W gives w exactly (principal
/// eigenvector); otherwise Gaussian randomization recovers one.
///
/// Slot n's problem, normalized by the noise powers (B = BoundBudget(q[n],
/// phi[n]); snr_i = S_i / s_i, a_i = c_i / s_i in 1/(unit array gain);
/// x_i = |g_i^H w|^2 = tr(G_i W), G_i = g_i g_i^H; t = |w|^2 = tr W):
///
///     r_u - r_e = f1(x_u) - f2(x_u) - f3(x_e) + f4(x_e)              [bit/s/Hz]
///     f1 = log2(1 + snr_u + a_u x_u),  f2 = log2(1 + a_u x_u),
///     f3 = log2(1 + snr_e + a_e x_e),  f4 = log2(1 + a_e x_e),
///
///     maximize  dt (f1 - f2 - f3 + f4 - mu t),  mu = lambda P_J  [bit/s/Hz per unit |w|^2]
///     over      W >= 0 (Hermitian), tr W <= 1.
///
/// -f2 and -f3 are convex in W: SCA replaces them by their tangents at the
/// current beam (global lower bounds, exact at the beam). The concave f1 and
/// f4 are replaced inside the SDP by the minorant that follows from
/// ln t >= 1 - 1/t with t = u / u0 (u the log's argument, u0 its value at
/// the current beam):
///
///     log2 u >= log2 u0 + (1 - u0 / u) / ln 2,   equality and equal slope at u = u0,
///
/// which is concave in u and SDP-representable: maximize -v / ln 2 with the
/// 2x2 LMI [[v, 1], [1, u / u0]] >= 0 (v >= u0 / u), u / u0 affine in W.
/// The surrogate is then a concave lower bound of r_u - r_e - mu t that is
/// tight with matching gradient at the current beam, so each SCA step is one
/// SDP solve and never lowers the objective (minorize-maximize). u / u0 is
/// ~1 near the current beam, which keeps the SDP well scaled although the
/// jamming-to-noise ratios a x reach 1e5.
///
/// Why not tangent cuts (hypograph variables in an LP block, Kelley cutting
/// planes, the first version of this file): exact for f1, f4 but it needed
/// ~12 CSDP solves per SCA step and a cut pool of hundreds of constraints;
/// on the paper scenario it took 258 s for SEE 0.04459 where this took
/// ~0.7 s from zero beams (1438 solves of ~0.5 ms, all rank one, with the
/// 4 x 4 embedded Y of the time) and ~25 ms from converged beams, for SEE
/// 0.0445938.
///
/// Span reduction (reduce_to_span): let P project onto S = span{g_u, g_e}.
/// For any feasible W, W' = P W P is feasible and no worse: it is PSD,
/// tr(G_i W') = g_i^H P W P g_i = g_i^H W g_i (P g_i = g_i), so x_u, x_e are
/// unchanged, and tr W' = tr(P W) = tr W - tr((I - P) W) <= tr W (the last
/// trace is of a PSD matrix), which with mu >= 0 does not lower the
/// objective. So the optimum is attained with W = Q Y Q^H, Q an orthonormal
/// basis of S (dim r <= 2), Y >= 0 r x r with tr Y <= 1, and w = Q y. The
/// SDP then has an r x r real block (see "Real Y") instead of 2K x 2K (K =
/// 16 elements).
///
/// Real Y: the span basis is phased so that h_e = Q^H g_e is real, and
/// h_u = (q1^H g_u, 0) gives a real h_u h_u^H. With real symmetric data
/// G_u, G_e the complex problem has a real optimum: for any feasible Y,
/// Re Y = (Y + conj Y) / 2 is PSD, has the same trace and the same
/// tr(G Y). So with the span reduction Y is a real r x r block (2 x 2:
/// 7 rows of X per slot instead of 9, measured in docs/performance.md).
///
/// Without the span reduction, complex Hermitian Y enters CSDP as its real embedding
/// [[Re Y, -Im Y], [Im Y, Re Y]] (PSD iff Y is; tr(M Y) = tr(M^ Y^) / 2 for
/// Hermitian M). The solver's block need not have that structure exactly;
/// it is symmetrized back (Y = (X11 + X22)/2 + i (X21 - X12)/2), which keeps
/// every tr(M^ X) of the problem.
///
/// Acceptance: SCA steps are measured with the exact r_u - r_e - mu t; at the
/// end of a slot the beam with the best true parametric objective
/// dt (max(0, r_u - r_e) - mu t) among {SCA result, the slot's starting beam,
/// w = 0} is kept; a tie goes to the SCA result (so progress of r_u - r_e
/// while it is still below zero is not lost), w = 0 wins only when strictly
/// better. So, by Dinkelbach's
/// argument, the mission SEE by the bound never falls; OptimizeBeams checks
/// it at the end anyway (and returns the input if rounding made it fall).

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "models/plan.hpp"
#include "models/slot_scorer.hpp"
#include "models/validation.hpp"
#include "planners/ao/objective.hpp"
#include "planners/ao/beam_surrogate.hpp"
#include "planners/solvers/csdp_sdp.hpp"

namespace uavsec {

struct BeamBlockOptions {
  int max_dinkelbach_iterations{10};  ///< outer updates of lambda
  double dinkelbach_tolerance{1e-9};  ///< stop when the SEE gains less than this [bit/Hz/J]
  int max_sca_iterations{10};         ///< linearizations per slot and lambda
  double sca_tolerance{1e-7};         ///< stop a slot when its objective gains less [bit/Hz]
  int randomization_draws{32};        ///< Gaussian draws when W is not rank one
  std::uint64_t seed{1};              ///< of the Gaussian draws (deterministic per slot)
  double rank_one_tolerance{1e-6};    ///< W counts as rank one when lambda_2 <= this * lambda_1
  bool reduce_to_span{true};          ///< solve in span{g_user, g_eve} (exact, see above) or in all K dimensions
  /// How each SCA step's surrogate is solved: the exact 3-unknown barrier
  /// solver of beam_surrogate.hpp (the default; needs reduce_to_span; the
  /// same optimum as CSDP to CSDP's tolerance, without its per-call cost),
  /// or CSDP (the reference, and the only choice without reduce_to_span).
  /// A barrier solve that does not converge falls back to CSDP for that step
  /// (counted in barrier_fallbacks).
  enum class Solver { kCsdp, kBarrier };
  Solver solver{Solver::kBarrier};
  SdpOptions sdp{};                   ///< CSDP's tolerances

  /// @throws std::invalid_argument naming every bad field.
  void Validate() const;
  /// Records every broken rule in `c`.
  void Check(const FieldChecker& c) const;
};

struct BeamBlockReport {
  bool ok{true};              ///< false if any SDP solve failed (that slot kept its beam)
  std::string status;         ///< "ok" or what failed, slot by slot
  int sdp_solves{0};
  int rank_one_exact{0};      ///< slot solutions whose W was rank one
  int randomized{0};          ///< slot solutions recovered by Gaussian randomization
  int barrier_fallbacks{0};   ///< beam_solver=barrier steps that did not converge and went to CSDP
  int dinkelbach_iterations{0};
  int sca_iterations{0};      ///< accepted SCA steps, all slots
  double see_initial_bit_per_hz_per_j{0.0};  ///< input plan's SEE by the bound
  double see_final_bit_per_hz_per_j{0.0};    ///< returned plan's SEE by the bound
  std::vector<double> see_history;           ///< SEE after each Dinkelbach iteration (index 0: input)
};

/// Outcome of one slot's step.
struct SlotBeamResult {
  Eigen::VectorXcd w;        ///< the slot's beam to use (|w| <= 1)
  double objective{0.0};     ///< dt (max(0, r_u - r_e) - mu |w|^2) at w [bit/Hz]
  bool ok{true};             ///< false if an SDP solve failed (w is then the starting beam)
  int csdp_code{0};          ///< the failing solve's code when !ok
  SdpStatus sdp_status{SdpStatus::kOptimal};
  int sdp_solves{0};
  int sca_iterations{0};     ///< accepted SCA steps
  int rank_one_exact{0};
  int randomized{0};
  int barrier_fallbacks{0};  ///< beam_solver=barrier steps that did not converge and went to CSDP
};

/// One slot's beam problem (see the file comment). Immutable after
/// construction apart from Improve's inputs: safe to use one object per slot
/// from different threads.
class SlotBeamOptimizer {
 public:
  /// @param slot plan row n (1..N): with options.seed the key of the draws.
  /// @throws std::invalid_argument for invalid options; std::logic_error (a
  ///   caller's bug: a scorer's budget is always well formed) for dt_s <= 0,
  ///   or a budget with g_user, g_eve of different sizes or non-positive noise.
  SlotBeamOptimizer(const BoundLinkBudget& budget, double dt_s, int slot, const BeamBlockOptions& options);

  /// Improves `w_start` for the price mu = lambda P_J [bit/s/Hz per unit
  /// |w|^2] (>= 0); `round` (e.g. the Dinkelbach iteration) only enters the
  /// random draws' counter. Never returns a beam with a lower objective().
  SlotBeamResult Improve(const Eigen::VectorXcd& w_start, double power_price, int round) const;


  /// dt (max(0, r_u - r_e) - mu |w|^2) [bit/Hz], the true parametric objective.
  double Objective(const Eigen::VectorXcd& w, double power_price) const;
  /// dt (r_u - r_e - mu |w|^2) [bit/Hz], the smooth objective SCA ascends.
  double SmoothObjective(const Eigen::VectorXcd& w, double power_price) const;
  /// Dimension of the SDP's complex variable (r <= 2 with the span reduction, else K).
  int sdp_dimension() const { return static_cast<int>(basis_.cols()); }

 private:
  void CheckStep(const Eigen::VectorXcd& w_start, double power_price) const;
  // The slot's four blocks, appended to p->shapes.
  void AppendShapes(SdpProblem* p) const;
  // The surrogate at beam w: C's blocks first_block .. first_block + 3 and
  // the slot's five constraints (appended; other blocks' entries left empty).
  void FillSurrogate(const Eigen::VectorXcd& w, double power_price, int first_block, SdpProblem* p) const;
  // The same surrogate for SolveBeamSurrogate (real span basis only).
  BeamSurrogate Surrogate(const Eigen::VectorXcd& w, double power_price) const;
  // A beam from the solution's embedded Y block (principal eigenvector, or
  // Gaussian randomization when Y is not rank one), counted in res.
  Eigen::VectorXcd RecoverBeam(const Eigen::MatrixXd& y_block, double power_price, int round, int sca,
                               SlotBeamResult* res) const;

  BeamBlockOptions options_;
  double dt_s_;
  int slot_;
  double snr_u_, snr_e_, a_u_, a_e_;  // normalized budget
  Eigen::MatrixXcd basis_;            // K x r, orthonormal columns
  Eigen::VectorXcd g_u_, g_e_;        // K
  Eigen::VectorXcd h_u_, h_e_;        // r: basis^H g
  bool real_{false};                  // Y real r x r (span basis), else embedded 2r x 2r
  Eigen::MatrixXd hu_hat_, he_hat_;   // h h^H as the SDP block sees it
};

/// Returns `plan` with new beams in rows 1..N (positions and angles are not
/// touched). Slots are solved one after another; the random draws depend
/// only on (seed, slot, iteration, SCA step), so the result does not depend
/// on the order slots are visited in. The result's SEE by `objective` is
/// never below the input's: a slot's new beam is kept only if it does not
/// lower the slot's SDP objective (the bound's model, whatever `objective`),
/// and a Dinkelbach step only if `objective` does not fall.
Plan OptimizeBeams(const SlotScorer& scorer, const Plan& plan, const BeamBlockOptions& options,
                   PlanObjective& objective, BeamBlockReport* report = nullptr);
/// The same by the paper's bound (BoundObjective).
Plan OptimizeBeams(const SlotScorer& scorer, const Plan& plan, const BeamBlockOptions& options,
                   BeamBlockReport* report = nullptr);

}  // namespace uavsec
