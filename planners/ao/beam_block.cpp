#include "planners/ao/beam_block.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <Random123/boxmuller.hpp>
#include <Random123/philox.h>

#include "models/rates.hpp"
#include "models/see_bound.hpp"

namespace uavsec {

namespace {

constexpr double kLn2 = std::numbers::ln2;

double SquaredGain(const Eigen::VectorXcd& g, const Eigen::VectorXcd& w) { return std::norm(g.dot(w)); }

// The standard real embedding [[Re M, -Im M], [Im M, Re M]] of a Hermitian M.
Eigen::MatrixXd Embed(const Eigen::MatrixXcd& m) {
  const Eigen::Index r = m.rows();
  Eigen::MatrixXd e(2 * r, 2 * r);
  e.topLeftCorner(r, r) = m.real();
  e.topRightCorner(r, r) = -m.imag();
  e.bottomLeftCorner(r, r) = m.imag();
  e.bottomRightCorner(r, r) = m.real();
  return 0.5 * (e + e.transpose());  // exactly symmetric, as CSDP requires of C
}

// Inverse of Embed for a block that need not have the embedding's structure.
Eigen::MatrixXcd Unembed(const Eigen::MatrixXd& x) {
  const Eigen::Index r = x.rows() / 2;
  const Eigen::MatrixXd re = 0.5 * (x.topLeftCorner(r, r) + x.bottomRightCorner(r, r));
  const Eigen::MatrixXd im = 0.5 * (x.bottomLeftCorner(r, r) - x.topRightCorner(r, r));
  Eigen::MatrixXcd y(r, r);
  y.real() = re;
  y.imag() = im;
  return 0.5 * (y + y.adjoint());
}

// |w| <= 1 exactly (the plan's rule allows 1e-9; this leaves no doubt).
void ClipNorm(Eigen::VectorXcd& w) {
  const double n2 = w.squaredNorm();
  if (n2 > 1.0) w /= std::sqrt(n2);
  while (w.squaredNorm() > 1.0) w *= 1.0 - 1e-12;
}

}  // namespace

void BeamBlockOptions::Check(const FieldChecker& c) const {
  c.AtLeast("max_dinkelbach_iterations", max_dinkelbach_iterations, 1);
  c.NonNegative("dinkelbach_tolerance", dinkelbach_tolerance);
  c.AtLeast("max_sca_iterations", max_sca_iterations, 1);
  c.NonNegative("sca_tolerance", sca_tolerance);
  c.AtLeast("randomization_draws", randomization_draws, 0);
  c.InRange("rank_one_tolerance", rank_one_tolerance, 0.0, 1.0);
  c.Require(solver == Solver::kCsdp || reduce_to_span, "solver", "barrier",
            "needs reduce_to_span (its variable is the span's real 2 x 2 Y)");
  sdp.Check(c.Nested("sdp"));
}

void BeamBlockOptions::Validate() const { ValidateByCheck("BeamBlockOptions", *this); }

SlotBeamOptimizer::SlotBeamOptimizer(const BoundLinkBudget& b, double dt_s, int slot,
                                     const BeamBlockOptions& options)
    : options_((options.Validate(), options)), dt_s_(dt_s), slot_(slot) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::logic_error("SlotBeamOptimizer: dt_s = " + FieldChecker::Format(dt_s) + " must be > 0");
  }
  if (b.g_user.size() != b.g_eve.size() || b.g_user.size() == 0) {
    throw std::logic_error("SlotBeamOptimizer: g_user has " + std::to_string(b.g_user.size()) +
                                " entries, g_eve " + std::to_string(b.g_eve.size()));
  }
  if (!(b.noise_user_w > 0.0) || !(b.noise_eve_w > 0.0)) {
    throw std::logic_error("SlotBeamOptimizer: noise powers must be > 0");
  }
  // Raw powers are ~1e-10 W against 4e-15 W of noise: the solver only ever
  // sees SNRs and jamming-to-noise ratios per unit array gain.
  snr_u_ = b.bs_signal_user_w / b.noise_user_w;
  snr_e_ = b.bs_signal_eve_w / b.noise_eve_w;
  a_u_ = b.jam_user_w_per_gain / b.noise_user_w;
  a_e_ = b.jam_eve_w_per_gain / b.noise_eve_w;
  g_u_ = b.g_user;
  g_e_ = b.g_eve;
  const Eigen::Index k = g_u_.size();
  if (options_.reduce_to_span) {
    // Gram-Schmidt on (g_u, g_e); a g_e parallel to g_u leaves r = 1. The
    // phases are chosen so that h_e = Q^H g_e is real (q1^H g_e >= 0 by q1's
    // phase; q2^H g_e = |v| >= 0), and h_u = (q1^H g_u, 0) has a real
    // h_u h_u^H whatever its phase: see "Real Y" in the file comment.
    Eigen::VectorXcd q1 = g_u_.normalized();
    const std::complex<double> c = q1.dot(g_e_);
    if (std::abs(c) > 0.0) q1 *= c / std::abs(c);
    const Eigen::VectorXcd v = g_e_ - q1 * q1.dot(g_e_);
    const bool parallel = v.norm() <= 1e-10 * g_e_.norm();
    basis_.resize(k, parallel ? 1 : 2);
    basis_.col(0) = q1;
    if (!parallel) basis_.col(1) = v.normalized();
    real_ = true;
  } else {
    basis_ = Eigen::MatrixXcd::Identity(k, k);
  }
  h_u_ = basis_.adjoint() * g_u_;
  h_e_ = basis_.adjoint() * g_e_;
  if (real_) {
    // Imaginary parts are rounding (~1e-16 of the real ones).
    hu_hat_ = (h_u_ * h_u_.adjoint()).real();
    he_hat_ = (h_e_ * h_e_.adjoint()).real();
    hu_hat_ = 0.5 * (hu_hat_ + hu_hat_.transpose()).eval();
    he_hat_ = 0.5 * (he_hat_ + he_hat_.transpose()).eval();
  } else {
    hu_hat_ = Embed(h_u_ * h_u_.adjoint());
    he_hat_ = Embed(h_e_ * h_e_.adjoint());
  }
}

double SlotBeamOptimizer::SmoothObjective(const Eigen::VectorXcd& w, double mu) const {
  const double r_u = Rate_bps_per_hz(snr_u_ / (1.0 + a_u_ * SquaredGain(g_u_, w)));
  const double r_e = Rate_bps_per_hz(snr_e_ / (1.0 + a_e_ * SquaredGain(g_e_, w)));
  return dt_s_ * (r_u - r_e - mu * w.squaredNorm());
}

double SlotBeamOptimizer::Objective(const Eigen::VectorXcd& w, double mu) const {
  const double r_u = Rate_bps_per_hz(snr_u_ / (1.0 + a_u_ * SquaredGain(g_u_, w)));
  const double r_e = Rate_bps_per_hz(snr_e_ / (1.0 + a_e_ * SquaredGain(g_e_, w)));
  return dt_s_ * (SecrecyRate_bps_per_hz(r_u, r_e) - mu * w.squaredNorm());
}

void SlotBeamOptimizer::CheckStep(const Eigen::VectorXcd& w_start, double mu) const {
  if (w_start.size() != g_u_.size()) {
    // The caller's bug (a logic_error, exit 1), never the user's input.
    throw std::logic_error("SlotBeamOptimizer::Improve: beam has " + std::to_string(w_start.size()) +
                                " entries, the array " + std::to_string(g_u_.size()));
  }
  if (!(mu >= 0.0) || !std::isfinite(mu)) {
    throw std::logic_error("SlotBeamOptimizer::Improve: power_price = " + FieldChecker::Format(mu) +
                                " must be finite and >= 0");
  }
}

void SlotBeamOptimizer::AppendShapes(SdpProblem* p) const {
  // Blocks: Y (real r x r, or embedded 2r x 2r); the LMIs [[v, 1], [1, u/u0]] of f1
  // and f4; the slack of tr Y <= 1.
  const int r = static_cast<int>(basis_.cols());
  p->shapes.push_back({SdpBlockType::kMatrix, real_ ? r : 2 * r});
  p->shapes.push_back({SdpBlockType::kMatrix, 2});
  p->shapes.push_back({SdpBlockType::kMatrix, 2});
  p->shapes.push_back({SdpBlockType::kDiagonal, 1});
}

void SlotBeamOptimizer::FillSurrogate(const Eigen::VectorXcd& w, double mu, int b, SdpProblem* p) const {
  const Eigen::Index dim = hu_hat_.rows();
  const Eigen::MatrixXd eye = Eigen::MatrixXd::Identity(dim, dim);
  // tr(M Y) = tr(M^ X) / 2 in the real embedding; = tr(M X) for a real Y.
  const double half = real_ ? 1.0 : 0.5;
  const double x_u0 = SquaredGain(g_u_, w), x_e0 = SquaredGain(g_e_, w);
  // Tangents of the convex -f2, -f3 at the current beam.
  const double d2 = a_u_ / (kLn2 * (1.0 + a_u_ * x_u0));
  const double d3 = a_e_ / (kLn2 * (1.0 + snr_e_ + a_e_ * x_e0));
  // Minorants of f1 = log2(c1 + a_u x_u), f4 = log2(1 + a_e x_e) at u0.
  const double u1 = 1.0 + snr_u_ + a_u_ * x_u0, u4 = 1.0 + a_e_ * x_e0;

  p->c[b] = half * (-d2 * hu_hat_ - d3 * he_hat_ - mu * eye);
  for (const int j : {b + 1, b + 2}) {
    p->c[j] = Eigen::MatrixXd::Zero(2, 2);
    p->c[j](0, 0) = -1.0 / kLn2;
  }
  p->c[b + 3] = Eigen::MatrixXd::Zero(1, 1);

  SdpConstraint trace{p->EmptyBlocks(), 1.0};  // tr Y + s = 1
  trace.a[b] = half * eye;
  trace.a[b + 3] = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p->constraints.push_back(std::move(trace));
  for (const int j : {b + 1, b + 2}) {
    SdpConstraint one{p->EmptyBlocks(), 1.0};  // the LMI's off-diagonal entry is 1
    one.a[j] = Eigen::MatrixXd::Zero(2, 2);
    one.a[j](0, 1) = 0.5;  // upper triangle; CSDP counts it twice
    p->constraints.push_back(std::move(one));
  }
  // u/u0 - (a/u0) x = c0/u0 for f1 (with the LMI block b + 1) and f4 (b + 2).
  const double u0s[] = {u1, u4};
  const double a_s[] = {a_u_, a_e_};
  const double c0s[] = {1.0 + snr_u_, 1.0};
  const Eigen::MatrixXd* hats[] = {&hu_hat_, &he_hat_};
  for (int t = 0; t < 2; ++t) {
    SdpConstraint lin{p->EmptyBlocks(), c0s[t] / u0s[t]};
    lin.a[b] = -half * (a_s[t] / u0s[t]) * *hats[t];
    lin.a[b + 1 + t] = Eigen::MatrixXd::Zero(2, 2);
    lin.a[b + 1 + t](1, 1) = 1.0;
    p->constraints.push_back(std::move(lin));
  }
}

BeamSurrogate SlotBeamOptimizer::Surrogate(const Eigen::VectorXcd& w, double mu) const {
  // FillSurrogate's terms (see there) for a real Y: tr(C Y) - sum_t
  // u0_t / (ln 2 (c0_t + a_t tr(H_t Y))).
  const double x_u0 = SquaredGain(g_u_, w), x_e0 = SquaredGain(g_e_, w);
  const double d2 = a_u_ / (kLn2 * (1.0 + a_u_ * x_u0));
  const double d3 = a_e_ / (kLn2 * (1.0 + snr_e_ + a_e_ * x_e0));
  const int r = static_cast<int>(basis_.cols());
  BeamSurrogate s;
  s.dim = r;
  s.c.topLeftCorner(r, r) = -d2 * hu_hat_ - d3 * he_hat_ - mu * Eigen::MatrixXd::Identity(r, r);
  s.a[0].topLeftCorner(r, r) = a_u_ * hu_hat_;
  s.a[1].topLeftCorner(r, r) = a_e_ * he_hat_;
  s.offset = {1.0 + snr_u_, 1.0};
  s.weight = {(1.0 + snr_u_ + a_u_ * x_u0) / kLn2, (1.0 + a_e_ * x_e0) / kLn2};
  return s;
}

Eigen::VectorXcd SlotBeamOptimizer::RecoverBeam(const Eigen::MatrixXd& y_block, double mu, int round, int sca,
                                                SlotBeamResult* res) const {
  const int r = static_cast<int>(basis_.cols());
  const Eigen::MatrixXcd y_best =
      real_ ? Eigen::MatrixXcd(0.5 * (y_block + y_block.transpose()).cast<std::complex<double>>()) : Unembed(y_block);
  // The surrogate's optimum bounds the step's gain, but CSDP returns it to
  // ~1e-8 only and steps near convergence gain less: SCA stops on the
  // measured gain instead.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXcd> eig(y_best);
  const Eigen::VectorXd lambda = eig.eigenvalues().cwiseMax(0.0);  // ascending
  const double l1 = lambda(r - 1);
  const double l2 = r > 1 ? lambda(r - 2) : 0.0;
  Eigen::VectorXcd w_new = basis_ * (std::sqrt(l1) * eig.eigenvectors().col(r - 1));
  ClipNorm(w_new);
  if (l2 <= options_.rank_one_tolerance * l1) {
    ++res->rank_one_exact;  // Y = l1 v v^H up to the tolerance: w is exact
    return w_new;
  }
  ++res->randomized;
  double best = SmoothObjective(w_new, mu);
  const double trace = lambda.sum();
  const Eigen::MatrixXcd root = eig.eigenvectors() * lambda.cwiseSqrt().asDiagonal();
  // Key (seed, slot), counter (round, SCA step, draw, chunk): the draws do
  // not depend on thread count or the order slots are visited in.
  r123::Philox4x64 rng;
  const r123::Philox4x64::key_type key = {{options_.seed, static_cast<std::uint64_t>(slot_)}};
  Eigen::VectorXcd z(r);
  for (int d = 0; d < options_.randomization_draws; ++d) {
    for (int i = 0; i < r; i += 2) {
      const r123::Philox4x64::ctr_type ctr = {{static_cast<std::uint64_t>(round), static_cast<std::uint64_t>(sca),
                                               static_cast<std::uint64_t>(d), static_cast<std::uint64_t>(i)}};
      const r123::Philox4x64::ctr_type u = rng(ctr, key);
      const r123::double2 n01 = r123::boxmuller(u[0], u[1]);
      const r123::double2 n23 = r123::boxmuller(u[2], u[3]);
      z(i) = std::complex<double>(n01.x, n01.y) * std::sqrt(0.5);  // CN(0, 1)
      if (i + 1 < r) z(i + 1) = std::complex<double>(n23.x, n23.y) * std::sqrt(0.5);
    }
    const Eigen::VectorXcd xi = basis_ * (root * z);  // ~ CN(0, W)
    const double norm = xi.norm();
    if (!(norm > 0.0)) continue;
    // Two scalings of each draw: as drawn (clipped to |w| <= 1) and to the
    // relaxed solution's power tr W.
    for (const double scale : {std::min(1.0, 1.0 / norm), std::sqrt(std::min(trace, 1.0)) / norm}) {
      Eigen::VectorXcd cand = scale * xi;
      ClipNorm(cand);
      const double value = SmoothObjective(cand, mu);
      if (value > best) {
        best = value;
        w_new = cand;
      }
    }
  }
  return w_new;
}

SlotBeamResult SlotBeamOptimizer::Improve(const Eigen::VectorXcd& w_start, double mu, int round) const {
  CheckStep(w_start, mu);
  SlotBeamResult res;
  res.w = w_start;
  res.objective = Objective(w_start, mu);

  Eigen::VectorXcd w = w_start;
  double f = SmoothObjective(w, mu);
  for (int sca = 0; sca < options_.max_sca_iterations; ++sca) {
    Eigen::MatrixXd y_block;
    bool solved = false;
    if (options_.solver == BeamBlockOptions::Solver::kBarrier && real_) {
      const BeamSurrogateSolution b = SolveBeamSurrogate(Surrogate(w, mu));
      ++res.sdp_solves;
      // Not converged (never seen on the paper scenario or the 2 000 test
      // instances): this step falls back to CSDP, the reference, rather
      // than use a point of unknown accuracy.
      if (b.converged) {
        y_block = b.y;
        solved = true;
      } else {
        ++res.barrier_fallbacks;
      }
    }
    if (!solved) {
      SdpProblem p;
      AppendShapes(&p);
      p.c.resize(p.shapes.size());
      FillSurrogate(w, mu, 0, &p);
      const SdpSolution sol = SolveSdp(p, options_.sdp);
      ++res.sdp_solves;
      if (!sol.usable()) {
        res.ok = false;
        res.csdp_code = sol.csdp_code;
        res.sdp_status = sol.status;
        res.w = w_start;
        res.objective = Objective(w_start, mu);
        return res;
      }
      y_block = sol.x[0];
    }
    const Eigen::VectorXcd w_new = RecoverBeam(y_block, mu, round, sca, &res);
    const double f_new = SmoothObjective(w_new, mu);
    if (!(f_new > f)) break;  // recovery lost the gain: keep the current beam
    const double gain = f_new - f;
    w = w_new;
    f = f_new;
    ++res.sca_iterations;
    if (gain < options_.sca_tolerance) break;
  }

  // The true parametric objective decides: the SCA result if it does not
  // lower it, and w = 0 if that is strictly better still (jamming that
  // leaves r_u < r_e only costs power).
  const double f_sca = Objective(w, mu);
  if (f_sca >= res.objective) {
    res.w = w;
    res.objective = f_sca;
  }
  const Eigen::VectorXcd zero = Eigen::VectorXcd::Zero(w.size());
  const double f_zero = Objective(zero, mu);
  if (f_zero > res.objective) {
    res.w = zero;
    res.objective = f_zero;
  }
  return res;
}

Plan OptimizeBeams(const SlotScorer& scorer, const Plan& plan, const BeamBlockOptions& options,
                   BeamBlockReport* report) {
  BoundObjective bound(scorer);
  return OptimizeBeams(scorer, plan, options, bound, report);
}

Plan OptimizeBeams(const SlotScorer& scorer, const Plan& plan, const BeamBlockOptions& options,
                   PlanObjective& objective, BeamBlockReport* report) {
  options.Validate();
  const Scenario& s = scorer.scenario();
  const BoundScore initial = objective.Score(plan);  // checks the slot count
  const int n_slots = plan.num_slots();
  const double dt = s.dt_s();
  const double p_j = s.jammer.power_w;

  BeamBlockReport rep;
  rep.see_initial_bit_per_hz_per_j = initial.see_bit_per_hz_per_j;
  rep.see_history.push_back(initial.see_bit_per_hz_per_j);

  std::vector<SlotBeamOptimizer> slots;
  slots.reserve(n_slots);
  // Each slot's SDP is the bound's model (its link budget: the user's and
  // the pessimistic eve's gains); `objective` prices the energy and accepts.
  for (int n = 1; n <= n_slots; ++n) {
    slots.emplace_back(scorer.BoundBudget(plan.rows[n].q_m, plan.rows[n].phi_rad), dt, n, options);
  }

  Plan current = plan;
  double see = initial.see_bit_per_hz_per_j;
  for (int it = 1; it <= options.max_dinkelbach_iterations; ++it) {
    const double lambda = see;  // Dinkelbach: the current ratio prices the energy
    Plan candidate = current;
    for (int n = 1; n <= n_slots; ++n) {
      const SlotBeamResult r = slots[n - 1].Improve(current.rows[n].w, lambda * p_j, it);
      rep.sdp_solves += r.sdp_solves;
      rep.rank_one_exact += r.rank_one_exact;
      rep.randomized += r.randomized;
      rep.barrier_fallbacks += r.barrier_fallbacks;
      rep.sca_iterations += r.sca_iterations;
      if (!r.ok) {
        rep.ok = false;
        if (!rep.status.empty()) rep.status += "; ";
        rep.status += "iteration " + std::to_string(it) + " slot " + std::to_string(n) + ": CSDP returned " +
                      std::to_string(r.csdp_code) + " (" + ToString(r.sdp_status) + "), beam kept";
      }
      candidate.rows[n].w = r.w;
    }
    ++rep.dinkelbach_iterations;
    const double see_new = objective.Score(candidate).see_bit_per_hz_per_j;
    if (!(see_new >= see)) break;  // only rounding can do this; keep the better plan
    const double gain = see_new - see;
    current = std::move(candidate);
    see = see_new;
    rep.see_history.push_back(see);
    if (gain < options.dinkelbach_tolerance) break;
  }

  // The promise: never below the input's SEE by the objective.
  if (!(see >= initial.see_bit_per_hz_per_j)) {
    current = plan;
    see = initial.see_bit_per_hz_per_j;
  }
  rep.see_final_bit_per_hz_per_j = see;
  if (rep.ok) rep.status = "ok";
  if (report != nullptr) *report = std::move(rep);
  return current;
}

}  // namespace uavsec
