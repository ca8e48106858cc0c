// Over 500 lines: the derivation below and the one NLP that implements it
// (TrajectoryNlp: rows, gradient and Hessian change together).
#include "planners/ao/trajectory_block.hpp"

// The trajectory block (paper Section III-A, eqs. 16-18), derived here in
// full because the paper states the reformulation but not the surrogate.
//
// Notation. Slot n = 1..N uses q[n]; q[0] = q_I and q[N] = q_F are constants,
// so the variables are the horizontal positions of q[1..N-1] (z stays at
// each row's H_J). The current (last accepted) trajectory is q_k. Rates are
// in nats inside the surrogate (ln) and converted with 1/ln 2.
//
// Rates with the array gains frozen. For slot n, with the angles phi[n] and
// the beam w[n] fixed, G_u = |g_user^H w|^2 and G_e = |g_eve^H w|^2 depend on
// q[n] only through the direction of the user / nominal eve seen from the
// UAV. Like the paper (its eq. 17 writes them as constants of the
// subproblem), they are held at q_k's values; the trust region
// |q[n] - q_k[n]| <= delta keeps that honest, and every round is accepted
// only if the objective's TRUE SEE (gains recomputed; the bound's, ScorePlanByBound, for
// objective=bound) rises.
// Normalized by the noise:
//   snr_u = P_B beta_Bu |g_Bu^H w_B|^2 / sigma_u^2,   K_u = P_J beta0 G_u / sigma_u^2,
//   snr_e = P_B beta_Be(dBe~) |g_Be^H w_B|^2 / sigma_e^2, K_e = P_J beta0 G_e / sigma_e^2,
//   D(q) = |q - q_u|^2 (3-D),  F(q) = H_J^2 + (rho(q) + eps)^2 = dJe~^2,
//   rho(q) = |q_xy - qe~_xy|,  p_u = alpha_Ju / 2,  p_e = alpha_Je / 2,
//   r_u - r_e = ln(1 + snr_u + K_u D^-p_u) - ln(1 + K_u D^-p_u)              (T1, T2)
//             - ln(1 + snr_e + K_e F^-p_e) + ln(1 + K_e F^-p_e).             (T3, T4)
// With psi_A(L) = -ln(A + K L^-p):  psi' = p K L^-p-1 / (A + K L^-p) > 0 and
// psi'' = -p K L^-p-2 ((p+1) A + K L^-p) / (A + K L^-p)^2 < 0, so psi_A is
// concave increasing and -psi_A = ln(A + K L^-p) is convex decreasing in L.
//
// Concave minorant of r_u - r_e, tight at q_k (SCA):
//  T1 = -psi_{1+snr_u}(D): convex in D, so its tangent in D at D_k is a
//       lower bound; the tangent is c1 D(q) + const with c1 = -psi'(D_k) < 0,
//       and D(q) is convex in q, so c1 D(q) is concave in q.
//  T2 = psi_1(D): the paper's mu (e^{2 mu / alpha_Ju} <= D) makes this
//       concave in mu, and the constraint is convexified by replacing the
//       convex D(q) by its tangent L_u(q) = D_k + grad D(q_k).(q - q_k) <= D(q).
//       Since psi is increasing, the constraint is active at the optimum, so
//       mu is eliminated: T2 >= psi_1(L_u(q)), concave in q (concave of affine).
//  T3 = psi_{1+snr_e}(F): the same with the paper's tau and F's tangent
//       L_F(q) = F_k + grad F(q_k).(q - q_k) <= F(q) (F is convex in q).
//  T4 = -psi_1(F): tangent in F at F_k, c4 F(q) + const with c4 < 0, concave
//       because F is convex. rho is smoothed to sqrt(|.|^2 + s^2) (s = 1 mm)
//       for IPOPT's second derivatives; the constant uses F_s(q_k), so the
//       term stays exactly tight at q_k (the smoothing changes F by
//       ~eps s^2 / rho elsewhere, far below anything the SEE can see).
//  A slot whose bound secrecy rate is clipped at q_k (r_u - r_e < 0) uses 0
//  instead, which is also a lower bound of max(0, r_u - r_e) tight at q_k.
//
// Propulsion, v[n] = |q[n] - q[n-1]| / dt:
//  kExact: P_UAV(v) dt itself (PropulsionPower_w) with exact derivatives in
//       w = |step|^2: blade P0 (1 + 3 w / (U^2 dt^2)), induced
//       P1 y(a) with a = w / (2 v0^2 dt^2), y = (sqrt(1 + a^2) - a)^(1/2)
//       = (r + a)^(-1/2), r = sqrt(1 + a^2), dy/da = -y / (2 r),
//       d2y/da2 = y (r + 2a) / (4 r^3); parasite 0.5 r_drag rho S A |step|^3 / dt^3.
//  kInducedSca: the paper's chi (Zeng et al.'s y): P1 y[n] dt with
//       1/y^2 <= y^2 + |step|^2 / (v0 dt)^2; the right side is convex in
//       (y, step), so its tangent at (y_k, step_k) is a lower bound and
//       1/y^2 <= y_k^2 + 2 y_k (y - y_k) + (2 step_k.step - |step_k|^2) / (v0 dt)^2
//       is a convex constraint whose y's are all >= the true induced factor
//       (conservative), with equality at q_k for y_k = y(a_k).
//
// Dinkelbach: with lambda_k = SEE(q_k) by the bound, one round solves
//   max  sum_n r_sur[n] dt / ln 2 - lambda_k (E_prop_sur + E_MA + E_com)
// subject to the speed limits |step_n|^2 <= (V_max dt)^2 and the trust
// region |q[n] - q_k[n]|^2 <= delta^2, started at q_k where the objective is
// R_k - lambda_k E_k = 0 (tight surrogate; checked every round). Any point
// with objective >= 0 has true R - lambda_k E >= 0, i.e. SEE >= lambda_k, up
// to the frozen array gains: the true bound SEE decides (see the header for
// the backtracking and the trust-region updates). With kExact the energy
// part is exact rather than an upper bound, so only the rate part is a
// minorant; the acceptance test is what guarantees monotonicity either way.
//
// The per-waypoint box |x - x_k|, |y - y_k| <= min(delta, 0.75 L_k / |grad L_k|_1)
// (as variable bounds, which IPOPT never leaves) keeps the tangents L_u, L_F
// above a quarter of their value at every iterate, so psi is always defined.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "models/keep_out.hpp"
#include "models/propulsion.hpp"
#include "models/rates.hpp"
#include "models/see_bound.hpp"
#include "models/validation.hpp"
#include "planners/ao/beam_transport.hpp"
#include "planners/solvers/ipopt_nlp.hpp"

namespace uavsec {
namespace {

constexpr double kRhoSmoothing_m = 1e-3;  // s in rho_s = sqrt(rho^2 + s^2)
// The linearized distance powers L_u, L_F must stay positive. Bounding each
// waypoint's box so that the tangent can lose at most this share of its
// value keeps them positive at every IPOPT iterate (IPOPT keeps bounds).
constexpr double kMaxTangentDrop = 0.75;
// A round whose step, backtracked to 2^-kBacktracks of its length, still
// lowers the SEE shrinks the trust region below that; once it is below this
// share of TrajectoryBlockOptions::trust_region_m the block ends (the frozen
// array gains then mislead the model at any scale worth a solve).
constexpr int kBacktracks = 3;
constexpr double kMinTrustRegionShare = 1e-3;
// Extra clearance of the keep-out lines beyond the grown shapes [m]: IPOPT
// meets constraints only to ~1e-8.
constexpr double kKeepOutMargin_m = 1e-3;
// MUMPS workspace margin for these small KKT systems (see NlpOptions).
constexpr int kMumpsMemPercent = 10;
// IPOPT's starting barrier parameter for an SCA round (see OptimizeTrajectory).
constexpr double kIpoptMuInit = 1e-5;
// How far a round's warm start (the previous round's multipliers) is pushed
// inside its bounds (see OptimizeTrajectory).
constexpr double kWarmStartPush = 1e-5;

/// Value, gradient and Hessian of a scalar function of one 2-D point.
struct Quad2 {
  double value{0.0};
  Eigen::Vector2d grad{Eigen::Vector2d::Zero()};
  Eigen::Matrix2d hess{Eigen::Matrix2d::Zero()};
};

struct Curve {
  double value{0.0}, d1{0.0}, d2{0.0};
};

/// psi_A(L) = -ln(A + K L^-p) and its derivatives in L (formulas above).
Curve NegLogJam(double a, double k, double p, double l) {
  const double lp = std::pow(l, -p);
  const double s = a + k * lp;
  return {-std::log(s), p * k * lp / (l * s), -p * k * lp * ((p + 1.0) * a + k * lp) / (l * l * s * s)};
}

/// f(L(q)) for an affine L(q) = l0 + g.(q - q0).
Quad2 OfAffine(const Curve& c, const Eigen::Vector2d& g) { return {c.value, c.d1 * g, c.d2 * g * g.transpose()}; }

/// Blade-profile and parasite parts of P_UAV dt [J] for a horizontal step
/// `d` [m] (dz2 = squared vertical step, a constant), derivatives in d.
Quad2 BladeAndParasiteEnergy(const PropulsionParams& p, const Eigen::Vector2d& d, double dz2, double dt) {
  Quad2 e;
  const double w = d.squaredNorm() + dz2;
  const double blade_per_w = 3.0 * p.p0_w / (p.u_tip_sq_m2_per_s2 * dt);  // d(blade energy)/dw
  e.value = p.p0_w * dt + blade_per_w * w;
  e.grad = 2.0 * blade_per_w * d;
  e.hess = 2.0 * blade_per_w * Eigen::Matrix2d::Identity();
  const double cd = 0.5 * p.drag_ratio * p.air_density_kg_per_m3 * p.rotor_solidity * p.rotor_disc_area_m2;
  const double s = std::sqrt(w);
  const double c = cd / (dt * dt);  // parasite energy = c s^3
  e.value += c * s * s * s;
  e.grad += 3.0 * c * s * d;
  if (s > 0.0) e.hess += 3.0 * c * (s * Eigen::Matrix2d::Identity() + d * d.transpose() / s);
  return e;
}

/// The induced factor y = (sqrt(1 + a^2) - a)^(1/2), a = v^2 / (2 v0^2),
/// in its cancellation-free form 1 / sqrt(sqrt(1 + a^2) + a).
double InducedFactor(const PropulsionParams& p, double speed_mps) {
  const double a = speed_mps * speed_mps / (2.0 * p.v0_mps * p.v0_mps);
  return 1.0 / std::sqrt(std::hypot(1.0, a) + a);
}

/// P1 y dt [J] for a step, derivatives in d (formulas above).
Quad2 InducedEnergy(const PropulsionParams& p, const Eigen::Vector2d& d, double dz2, double dt) {
  const double c = 1.0 / (2.0 * p.v0_mps * p.v0_mps * dt * dt);  // da/dw
  const double a = (d.squaredNorm() + dz2) * c;
  const double r = std::hypot(1.0, a);
  const double y = 1.0 / std::sqrt(r + a);
  const double g1 = p.p1_w * dt * (-y / (2.0 * r)) * c;                             // d/dw
  const double g2 = p.p1_w * dt * (y * (r + 2.0 * a) / (4.0 * r * r * r)) * c * c;  // d2/dw2
  return {p.p1_w * dt * y, 2.0 * g1 * d, 2.0 * g1 * Eigen::Matrix2d::Identity() + 4.0 * g2 * d * d.transpose()};
}

/// Slot n's concave minorant of r_u - r_e [nats], tight at q_k[n].
struct SlotRateModel {
  bool used{false};
  Eigen::Vector2d q_k{Eigen::Vector2d::Zero()};
  // User: D(q) = dz2_u + |q - u|^2.
  Eigen::Vector2d u_xy{Eigen::Vector2d::Zero()};
  double dz2_u{0.0}, k_u{0.0}, a_u{1.0}, p_u{1.0}, d_k{1.0}, c1{0.0};
  Eigen::Vector2d grad_d_k{Eigen::Vector2d::Zero()};
  // Eve (bound): F(q) = h2 + (rho + eps)^2.
  Eigen::Vector2d e_xy{Eigen::Vector2d::Zero()};
  double h2{0.0}, eps{0.0}, k_e{0.0}, a_e{1.0}, p_e{1.0}, f_k{1.0}, c4{0.0};
  Eigen::Vector2d grad_f_k{Eigen::Vector2d::Zero()};
  double constant{0.0};

  Quad2 Smoothed_F(const Eigen::Vector2d& q) const {
    const Eigen::Vector2d r = q - e_xy;
    const double rho = std::sqrt(r.squaredNorm() + kRhoSmoothing_m * kRhoSmoothing_m);
    const Eigen::Vector2d u = r / rho;
    const double t = rho + eps;
    return {h2 + t * t, 2.0 * t * u,
            2.0 * u * u.transpose() + 2.0 * t / rho * (Eigen::Matrix2d::Identity() - u * u.transpose())};
  }

  Quad2 Evaluate(const Eigen::Vector2d& q) const {
    Quad2 s;
    if (!used) return s;
    s.value = constant;
    if (k_u > 0.0) {
      const Eigen::Vector2d r = q - u_xy;
      s.value += c1 * (dz2_u + r.squaredNorm());  // T1
      s.grad += 2.0 * c1 * r;
      s.hess += 2.0 * c1 * Eigen::Matrix2d::Identity();
      const Quad2 t2 = OfAffine(NegLogJam(1.0, k_u, p_u, d_k + grad_d_k.dot(q - q_k)), grad_d_k);
      s.value += t2.value, s.grad += t2.grad, s.hess += t2.hess;
    }
    if (k_e > 0.0) {
      const Quad2 t3 = OfAffine(NegLogJam(a_e, k_e, p_e, f_k + grad_f_k.dot(q - q_k)), grad_f_k);
      const Quad2 f = Smoothed_F(q);
      s.value += t3.value + c4 * f.value;  // T3 + T4
      s.grad += t3.grad + c4 * f.grad;
      s.hess += t3.hess + c4 * f.hess;
    }
    return s;
  }
};

SlotRateModel BuildRateModel(const SlotScorer& scorer, const PlanRow& row, const SlotBoundTerms& terms) {
  const Scenario& s = scorer.scenario();
  SlotRateModel m;
  m.used = terms.rate_user_bps_per_hz - terms.rate_eve_bound_bps_per_hz >= 0.0;
  if (!m.used) return m;
  const BoundLinkBudget b = scorer.BoundBudget(row.q_m, row.phi_rad);
  const double gain_u = std::norm(b.g_user.dot(row.w));  // |g_user^H w|^2 (dot conjugates its left side)
  const double gain_e = std::norm(b.g_eve.dot(row.w));
  const double jam0 = s.jammer.power_w * s.beta0();
  m.q_k = row.q_m.head<2>();

  m.u_xy = s.user.position_m.head<2>();
  m.dz2_u = std::pow(row.q_m.z() - s.user.position_m.z(), 2);
  // The map's blockage factors enter as constants of the round, taken at
  // q_k: they are piecewise constant in q (no useful gradient), and the
  // round's result is accepted only if the true SEE (at the new q, with the
  // new factors) does not fall.
  m.k_u = jam0 * b.jam_user_link_factor * gain_u / b.noise_user_w;
  m.a_u = 1.0 + b.bs_signal_user_w / b.noise_user_w;
  m.p_u = 0.5 * s.path_loss.jammer_user;
  m.d_k = (row.q_m - s.user.position_m).squaredNorm();
  m.grad_d_k = 2.0 * (m.q_k - m.u_xy);

  m.e_xy = s.eve.nominal_position_m.head<2>();
  m.h2 = s.mission.altitude_m * s.mission.altitude_m;
  m.eps = s.eve.radius_m;
  m.k_e = jam0 * b.jam_eve_link_factor * gain_e / b.noise_eve_w;
  m.a_e = 1.0 + b.bs_signal_eve_w / b.noise_eve_w;
  m.p_e = 0.5 * s.path_loss.jammer_eve;
  const Eigen::Vector2d to_eve = m.q_k - m.e_xy;
  const double rho_k = to_eve.norm();
  m.f_k = std::pow(BoundJammerEveDistance_m(s.mission.altitude_m, rho_k, m.eps), 2);
  // F is convex; at rho = 0 (right above qe~) zero is a subgradient.
  m.grad_f_k = rho_k > 0.0 ? Eigen::Vector2d(2.0 * (rho_k + m.eps) * to_eve / rho_k) : Eigen::Vector2d::Zero();

  m.constant = 0.0;
  if (m.k_u > 0.0) {
    m.c1 = -NegLogJam(m.a_u, m.k_u, m.p_u, m.d_k).d1;
    m.constant += std::log(m.a_u + m.k_u * std::pow(m.d_k, -m.p_u)) - m.c1 * m.d_k;
  } else {
    m.constant += std::log(m.a_u);  // no jamming at the user: r_u is a constant
  }
  if (m.k_e > 0.0) {
    m.c4 = -NegLogJam(1.0, m.k_e, m.p_e, m.f_k).d1;
    m.constant += std::log(1.0 + m.k_e * std::pow(m.f_k, -m.p_e)) - m.c4 * m.Smoothed_F(m.q_k).value;
  } else {
    m.constant -= std::log(m.a_e);
  }
  return m;
}

/// One round's NLP and its index bookkeeping. Problem()'s callbacks point into
/// this object, which must outlive the solve.
/// Variables: x = (x_1, y_1, ..., x_M, y_M [, chi_1 .. chi_N]), M = N - 1.
/// Constraints: speed n = 1..N, trust region j = 1..M [, induced n = 1..N].
class TrajectoryNlp {
 public:
  TrajectoryNlp(const SlotScorer& scorer, const Plan& plan, const BoundScore& score, double trust_region_m,
                PropulsionSurrogate propulsion, const std::vector<KeepOut>& keep_outs)
      : s_(scorer.scenario()),
        n_(plan.num_slots()),
        m_(n_ - 1),
        dt_(s_.dt_s()),
        induced_sca_(propulsion == PropulsionSurrogate::kInducedSca),
        lambda_(score.see_bit_per_hz_per_j),
        fixed_energy_j_(score.ma_energy_j + score.transmit_energy_j) {
    for (const PlanRow& r : plan.rows) q_k_.push_back(r.q_m.head<2>());
    for (int n = 1; n <= n_; ++n) {
      const double dz = plan.rows[n].q_m.z() - plan.rows[n - 1].q_m.z();
      dz2_.push_back(dz * dz);
      const double step = (plan.rows[n].q_m - plan.rows[n - 1].q_m).norm();
      // Never tighter than the current step: a plan valid within the
      // tolerance stays feasible at q_k.
      step_limit_m_.push_back(std::max(s_.mission.max_speed_mps * dt_, step));
      y_k_.push_back(InducedFactor(s_.propulsion, step / dt_));
    }
    for (int j = 1; j <= m_; ++j) rates_.push_back(BuildRateModel(scorer, plan.rows[j], score.slots[j - 1]));
    trust_region_m_ = trust_region_m;
    BuildKeepOutRows(keep_outs);
    BuildHessianStructure();
    expected_objective_ = lambda_ * score.total_energy_j;
    for (int j = 1; j <= m_; ++j) {
      const SlotBoundTerms& t = score.slots[j - 1];
      if (rates_[j - 1].used) expected_objective_ -= (t.rate_user_bps_per_hz - t.rate_eve_bound_bps_per_hz) * dt_;
    }
  }

  NlpProblem Problem() const;
  /// The objective at q_k and what the scorer says it must be (tightness).
  double ObjectiveAt(const double* x) const { return Objective(x); }
  double expected_objective() const { return expected_objective_; }
  std::vector<double> StartPoint() const;

 private:
  int Qi(int j) const { return 2 * (j - 1); }       // index of point j's x (1 <= j <= M)
  int Yi(int n) const { return 2 * m_ + (n - 1); }  // index of slot n's induced factor
  bool Free(int j) const { return j >= 1 && j <= m_; }
  Eigen::Vector2d Point(const double* x, int j) const {
    return Free(j) ? Eigen::Vector2d(x[Qi(j)], x[Qi(j) + 1]) : q_k_[j];
  }
  Eigen::Vector2d Step(const double* x, int n) const { return Point(x, n) - Point(x, n - 1); }
  int NumVariables() const { return 2 * m_ + (induced_sca_ ? n_ : 0); }
  void BuildHessianStructure();
  int NumConstraints() const {
    return n_ + m_ + (induced_sca_ ? n_ : 0) + static_cast<int>(keep_out_rows_.size());
  }
  int KeepOutRow0() const { return n_ + m_ + (induced_sca_ ? n_ : 0); }
  void BuildKeepOutRows(const std::vector<KeepOut>& keep_outs);

  Quad2 SlotEnergy(const double* x, int n) const {
    const Eigen::Vector2d d = Step(x, n);
    Quad2 e = BladeAndParasiteEnergy(s_.propulsion, d, dz2_[n - 1], dt_);
    if (induced_sca_) {
      e.value += s_.propulsion.p1_w * dt_ * x[Yi(n)];
    } else {
      const Quad2 ind = InducedEnergy(s_.propulsion, d, dz2_[n - 1], dt_);
      // The value from the model itself, so that it matches the scorer's.
      e.value = PropulsionPower_w(s_.propulsion, std::sqrt(d.squaredNorm() + dz2_[n - 1]) / dt_) * dt_;
      e.grad += ind.grad;
      e.hess += ind.hess;
    }
    return e;
  }

  double Objective(const double* x) const {
    double rate = 0.0, energy = fixed_energy_j_;
    for (int j = 1; j <= m_; ++j) rate += rates_[j - 1].Evaluate(Point(x, j)).value;
    for (int n = 1; n <= n_; ++n) energy += SlotEnergy(x, n).value;
    return -rate * dt_ / std::numbers::ln2 + lambda_ * energy;
  }

  // Adds H (symmetric 2x2, d2/dstep2 of a function of step n) to the
  // lower-triangle Hessian values.
  void AddStepHessian(double* v, int n, const Eigen::Matrix2d& h) const {
    AddPointHessian(v, n, h);
    AddPointHessian(v, n - 1, h);
    if (Free(n) && Free(n - 1)) {
      double* c = v + cross_pos_[n - 1];
      c[0] -= h(0, 0), c[1] -= h(0, 1), c[2] -= h(1, 0), c[3] -= h(1, 1);
    }
  }
  void AddPointHessian(double* v, int j, const Eigen::Matrix2d& h) const {
    if (!Free(j)) return;
    double* d = v + diag_pos_[j - 1];
    d[0] += h(0, 0), d[1] += h(1, 0), d[2] += h(1, 1);
  }
  void AddStepGradient(double* g, int n, const Eigen::Vector2d& d) const {
    if (Free(n)) g[Qi(n)] += d.x(), g[Qi(n) + 1] += d.y();
    if (Free(n - 1)) g[Qi(n - 1)] -= d.x(), g[Qi(n - 1) + 1] -= d.y();
  }

  const Scenario& s_;
  int n_, m_;
  double dt_;
  bool induced_sca_;
  double lambda_;
  double fixed_energy_j_;
  double trust_region_m_{0.0};
  double expected_objective_{0.0};
  std::vector<Eigen::Vector2d> q_k_;  // rows 0..N
  std::vector<double> dz2_;           // slot n at n - 1
  std::vector<double> step_limit_m_;  // slot n at n - 1
  std::vector<double> y_k_;           // slot n at n - 1
  std::vector<SlotRateModel> rates_;  // point j at j - 1
  // Linearized keep-out constraints a^T q_j >= lower (see BuildKeepOutRows).
  struct KeepOutRow {
    int j{0};
    Eigen::Vector2d a{Eigen::Vector2d::Zero()};
    double lower{0.0};
  };
  std::vector<KeepOutRow> keep_out_rows_;
  // Hessian structure: per point its 2x2 lower triangle, per pair of
  // consecutive free points their 2x2 cross block, per chi its diagonal.
  std::vector<int> hess_rows_, hess_cols_;
  std::vector<int> diag_pos_;   // point j's 3 entries start at diag_pos_[j - 1]
  std::vector<int> cross_pos_;  // slot n's 4 (point n, point n-1) entries start at cross_pos_[n - 1]
  int y_hess_pos_{0};           // chi_1's diagonal entry
};

void TrajectoryNlp::BuildKeepOutRows(const std::vector<KeepOut>& keep_outs) {
  // Separating lines (SeparatingLines, models/keep_out.hpp), re-linearized
  // every round as the path slides along the shape; a shape farther from a
  // segment than the trust region lets its endpoints move (half per
  // coordinate, so sqrt(2) half in distance) adds no row.
  const double reach = std::sqrt(2.0) * trust_region_m_ + kKeepOutMargin_m;
  for (const KeepOutLine& l : SeparatingLines(keep_outs, q_k_, reach, kKeepOutMargin_m)) {
    if (Free(l.waypoint)) keep_out_rows_.push_back({l.waypoint, l.normal, l.lower});
  }
}

void TrajectoryNlp::BuildHessianStructure() {
  const auto add = [&](int r, int c) { hess_rows_.push_back(r), hess_cols_.push_back(c); };
  diag_pos_.assign(m_, 0);
  cross_pos_.assign(n_, -1);
  for (int j = 1; j <= m_; ++j) {
    const int i = Qi(j);
    diag_pos_[j - 1] = static_cast<int>(hess_rows_.size());
    add(i, i), add(i + 1, i), add(i + 1, i + 1);
    if (Free(j - 1)) {
      const int k = Qi(j - 1);
      cross_pos_[j - 1] = static_cast<int>(hess_rows_.size());
      add(i, k), add(i, k + 1), add(i + 1, k), add(i + 1, k + 1);
    }
  }
  y_hess_pos_ = static_cast<int>(hess_rows_.size());
  if (induced_sca_) {
    for (int n = 1; n <= n_; ++n) add(Yi(n), Yi(n));
  }
}

std::vector<double> TrajectoryNlp::StartPoint() const {
  std::vector<double> x(NumVariables());
  for (int j = 1; j <= m_; ++j) x[Qi(j)] = q_k_[j].x(), x[Qi(j) + 1] = q_k_[j].y();
  if (induced_sca_) {
    for (int n = 1; n <= n_; ++n) x[Yi(n)] = y_k_[n - 1];
  }
  return x;
}

NlpProblem TrajectoryNlp::Problem() const {
  NlpProblem p;
  p.num_variables = NumVariables();
  p.num_constraints = NumConstraints();
  p.x_start = StartPoint();
  p.x_lower.assign(p.num_variables, -kNlpInfinity);
  p.x_upper.assign(p.num_variables, kNlpInfinity);
  for (int j = 1; j <= m_; ++j) {
    const SlotRateModel& r = rates_[j - 1];
    double half = trust_region_m_;
    if (r.used && r.k_u > 0.0) half = std::min(half, kMaxTangentDrop * r.d_k / r.grad_d_k.lpNorm<1>());
    if (r.used && r.k_e > 0.0 && r.grad_f_k.lpNorm<1>() > 0.0) {
      half = std::min(half, kMaxTangentDrop * r.f_k / r.grad_f_k.lpNorm<1>());
    }
    for (int a = 0; a < 2; ++a) {
      p.x_lower[Qi(j) + a] = q_k_[j][a] - half;
      p.x_upper[Qi(j) + a] = q_k_[j][a] + half;
    }
  }
  if (induced_sca_) {
    // Every feasible y is >= the induced factor at the largest allowed speed.
    const double v_cap = *std::max_element(step_limit_m_.begin(), step_limit_m_.end()) / dt_;
    for (int n = 1; n <= n_; ++n) p.x_lower[Yi(n)] = 0.5 * InducedFactor(s_.propulsion, v_cap);
  }

  p.g_lower.assign(p.num_constraints, -kNlpInfinity);
  p.g_upper.assign(p.num_constraints, 0.0);
  for (int n = 1; n <= n_; ++n) p.g_upper[n - 1] = std::pow(step_limit_m_[n - 1], 2) - dz2_[n - 1];
  for (int j = 1; j <= m_; ++j) p.g_upper[n_ + j - 1] = trust_region_m_ * trust_region_m_;
  for (std::size_t r = 0; r < keep_out_rows_.size(); ++r) {
    p.g_lower[KeepOutRow0() + r] = keep_out_rows_[r].lower;
    p.g_upper[KeepOutRow0() + r] = kNlpInfinity;
  }

  // Jacobian structure, in the order jacobian() fills it.
  const auto add_point = [&](int row, int j) {
    if (!Free(j)) return;
    p.jacobian_rows.push_back(row), p.jacobian_cols.push_back(Qi(j));
    p.jacobian_rows.push_back(row), p.jacobian_cols.push_back(Qi(j) + 1);
  };
  for (int n = 1; n <= n_; ++n) add_point(n - 1, n), add_point(n - 1, n - 1);
  for (int j = 1; j <= m_; ++j) add_point(n_ + j - 1, j);
  if (induced_sca_) {
    for (int n = 1; n <= n_; ++n) {
      const int row = n_ + m_ + n - 1;
      add_point(row, n), add_point(row, n - 1);
      p.jacobian_rows.push_back(row), p.jacobian_cols.push_back(Yi(n));
    }
  }
  for (std::size_t r = 0; r < keep_out_rows_.size(); ++r) add_point(KeepOutRow0() + static_cast<int>(r), keep_out_rows_[r].j);

  p.hessian_rows = hess_rows_;
  p.hessian_cols = hess_cols_;

  const PropulsionParams& pp = s_.propulsion;
  const double v0dt2 = std::pow(pp.v0_mps * dt_, 2);
  const double rate_scale = dt_ / std::numbers::ln2;
  const int nvar = p.num_variables;

  p.objective = [this](const double* x) { return Objective(x); };
  p.gradient = [this, nvar, rate_scale](const double* x, double* g) {
    std::fill(g, g + nvar, 0.0);
    for (int j = 1; j <= m_; ++j) {
      const Eigen::Vector2d d = -rate_scale * rates_[j - 1].Evaluate(Point(x, j)).grad;
      g[Qi(j)] += d.x(), g[Qi(j) + 1] += d.y();
    }
    for (int n = 1; n <= n_; ++n) {
      AddStepGradient(g, n, lambda_ * SlotEnergy(x, n).grad);
      if (induced_sca_) g[Yi(n)] += lambda_ * s_.propulsion.p1_w * dt_;
    }
  };
  p.constraints = [this, v0dt2](const double* x, double* g) {
    for (int n = 1; n <= n_; ++n) g[n - 1] = Step(x, n).squaredNorm();
    for (int j = 1; j <= m_; ++j) g[n_ + j - 1] = (Point(x, j) - q_k_[j]).squaredNorm();
    if (induced_sca_) {
      for (int n = 1; n <= n_; ++n) {
        const double y = x[Yi(n)], yk = y_k_[n - 1];
        const Eigen::Vector2d dk = q_k_[n] - q_k_[n - 1];
        g[n_ + m_ + n - 1] =
            1.0 / (y * y) - 2.0 * yk * y + yk * yk - (2.0 * dk.dot(Step(x, n)) - dk.squaredNorm()) / v0dt2;
      }
    }
    for (std::size_t r = 0; r < keep_out_rows_.size(); ++r) {
      g[KeepOutRow0() + r] = keep_out_rows_[r].a.dot(Point(x, keep_out_rows_[r].j));
    }
  };
  p.jacobian = [this, v0dt2](const double* x, double* v) {
    int k = 0;
    const auto put_point = [&](int j, const Eigen::Vector2d& d) {
      if (Free(j)) v[k++] = d.x(), v[k++] = d.y();
    };
    for (int n = 1; n <= n_; ++n) {
      const Eigen::Vector2d d = 2.0 * Step(x, n);
      put_point(n, d), put_point(n - 1, -d);
    }
    for (int j = 1; j <= m_; ++j) put_point(j, 2.0 * (Point(x, j) - q_k_[j]));
    if (induced_sca_) {
      for (int n = 1; n <= n_; ++n) {
        const Eigen::Vector2d d = -2.0 * (q_k_[n] - q_k_[n - 1]) / v0dt2;
        put_point(n, d), put_point(n - 1, -d);
        const double y = x[Yi(n)];
        v[k++] = -2.0 / (y * y * y) - 2.0 * y_k_[n - 1];
      }
    }
    for (const KeepOutRow& r : keep_out_rows_) put_point(r.j, r.a);  // linear: no Hessian term
  };
  const int nnz_h = static_cast<int>(p.hessian_rows.size());
  p.hessian = [this, nnz_h, rate_scale](const double* x, double sigma, const double* lambda, double* v) {
    std::fill(v, v + nnz_h, 0.0);
    for (int j = 1; j <= m_; ++j) AddPointHessian(v, j, -sigma * rate_scale * rates_[j - 1].Evaluate(Point(x, j)).hess);
    const Eigen::Matrix2d two = 2.0 * Eigen::Matrix2d::Identity();
    for (int n = 1; n <= n_; ++n) AddStepHessian(v, n, sigma * lambda_ * SlotEnergy(x, n).hess + lambda[n - 1] * two);
    for (int j = 1; j <= m_; ++j) AddPointHessian(v, j, lambda[n_ + j - 1] * two);
    if (induced_sca_) {
      for (int n = 1; n <= n_; ++n) {
        const double y = x[Yi(n)];
        v[y_hess_pos_ + n - 1] += lambda[n_ + m_ + n - 1] * 6.0 / (y * y * y * y);
      }
    }
  };
  return p;
}

/// Whether no segment of `plan` collides with the world's map.
bool CollisionFree(const World& world, const Plan& plan) {
  std::vector<Eigen::Vector3d> path;
  path.reserve(plan.rows.size());
  for (const PlanRow& r : plan.rows) path.push_back(r.q_m);
  return !FirstPathCollision(world, path).has_value();
}

/// `plan` with rows 1..N-1 moved horizontally to `x`.
Plan WithWaypoints(const Plan& plan, const std::vector<double>& x) {
  Plan out = plan;
  for (int j = 1; j < plan.num_slots(); ++j) {
    out.rows[j].q_m.x() = x[2 * (j - 1)];
    out.rows[j].q_m.y() = x[2 * (j - 1) + 1];
  }
  return out;
}

/// reference + t (candidate - reference) in the waypoints' x and y.
Plan Blend(const Plan& reference, const Plan& candidate, double t) {
  Plan p = reference;
  for (int j = 1; j < p.num_slots(); ++j) {
    p.rows[j].q_m.head<2>() += t * (candidate.rows[j].q_m.head<2>() - reference.rows[j].q_m.head<2>());
  }
  return p;
}

/// Whether every step of `plan` is within max(V_max dt, the step in `reference`).
bool StepsWithinLimits(const Scenario& s, const Plan& reference, const Plan& plan) {
  const double limit = s.mission.max_speed_mps * s.dt_s();
  for (int n = 1; n <= plan.num_slots(); ++n) {
    const double ref = (reference.rows[n].q_m - reference.rows[n - 1].q_m).norm();
    if ((plan.rows[n].q_m - plan.rows[n - 1].q_m).norm() > std::max(limit, ref)) return false;
  }
  return true;
}

/// IPOPT meets the speed constraints only to its constr_viol_tol. The set of
/// trajectories within the limits is convex and contains `reference`, so the
/// largest blend reference + t (candidate - reference), t in [0, 1], that
/// keeps every step within its limit is found by bisection (t ~ 1 - 1e-9 in
/// practice, i.e. a pull-back of round-off size).
Plan PullBackIntoLimits(const Scenario& s, const Plan& reference, const Plan& candidate) {
  if (StepsWithinLimits(s, reference, candidate)) return candidate;
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (StepsWithinLimits(s, reference, Blend(reference, candidate, mid)) ? lo : hi) = mid;
  }
  return Blend(reference, candidate, lo);
}

double MaxMove_m(const Plan& a, const Plan& b) {
  double m = 0.0;
  for (std::size_t n = 0; n < a.rows.size(); ++n) m = std::max(m, (a.rows[n].q_m - b.rows[n].q_m).norm());
  return m;
}

}  // namespace

std::string ToString(PropulsionSurrogate surrogate) {
  switch (surrogate) {
    case PropulsionSurrogate::kExact:
      return "exact";
    case PropulsionSurrogate::kInducedSca:
      return "induced_sca";
  }
  return "unknown";
}

void TrajectoryBlockOptions::Check(const FieldChecker& c) const {
  c.AtLeast("max_sca_iterations", max_sca_iterations, 1);
  c.NonNegative("tolerance", tolerance);
  c.Positive("trust_region_m", trust_region_m);
  c.AtLeast("ipopt_max_iterations", ipopt_max_iterations, 1);
  c.Positive("ipopt_tolerance", ipopt_tolerance);
  c.Require(propulsion == PropulsionSurrogate::kExact || propulsion == PropulsionSurrogate::kInducedSca, "propulsion",
            std::to_string(static_cast<int>(propulsion)), "must be kExact or kInducedSca");
  c.Require(mumps_scaling == 0 || mumps_scaling == 77, "mumps_scaling", std::to_string(mumps_scaling),
            "must be 0 (none) or 77 (MUMPS's choice)");
}

void TrajectoryBlockOptions::Validate() const { ValidateByCheck("TrajectoryBlockOptions", *this); }

Plan OptimizeTrajectory(const SlotScorer& scorer, const Plan& plan, const TrajectoryBlockOptions& options,
                        TrajectoryBlockReport* report) {
  BoundObjective bound(scorer);
  return OptimizeTrajectory(scorer, plan, options, bound, report);
}

Plan OptimizeTrajectory(const SlotScorer& scorer, const Plan& plan, const TrajectoryBlockOptions& options,
                        PlanObjective& objective, TrajectoryBlockReport* report) {
  options.Validate();
  const Scenario& s = scorer.scenario();
  if (const auto violations = FindPlanViolations(scorer.world(), plan); !violations.empty()) {
    throw std::logic_error("OptimizeTrajectory: the input plan is not valid:\n" + FormatViolations(violations));
  }
  TrajectoryBlockReport local;
  TrajectoryBlockReport& rep = report != nullptr ? *report : local;
  rep = TrajectoryBlockReport{};
  rep.status = "ok";

  // `score` is the surrogate's expansion point, the bound's model whatever
  // the objective; `see` is the objective's verdict, which accepts.
  const bool by_bound = objective.kind() == ObjectiveKind::kBound;
  Plan current = plan;
  BoundScore score = ScorePlanByBound(scorer, current);
  double see = by_bound ? score.see_bit_per_hz_per_j : objective.Score(current).see_bit_per_hz_per_j;
  if (plan.num_slots() < 2) return current;  // no free waypoint

  NlpOptions nlp_options;
  nlp_options.max_iterations = options.ipopt_max_iterations;
  nlp_options.tolerance = options.ipopt_tolerance;
  nlp_options.mumps_mem_percent = kMumpsMemPercent;
  // Every round starts at the current, feasible trajectory, at most a trust
  // region away from the round's optimum: a small barrier start suits that
  // (IPOPT's 0.1 -> 1e-5 cut the block's instruction count by 36 % on the
  // paper scenario for the same SEE to 1e-11, docs/performance.md).
  nlp_options.mu_init = kIpoptMuInit;
  // MUMPS's own scaling is recomputed at every factorization and costs ~10 %
  // of these solves; the rows here (squared metres, and the objective's
  // terms in bit/Hz and joules times lambda) need none (the default
  // mumps_scaling = 0): the AO's plans move by a few 1e-6 m, every status
  // unchanged on the paper and urban scenarios.
  nlp_options.mumps_scaling = options.mumps_scaling;
  // With ipopt_warm_start, round k + 1 starts near round k's result (at it,
  // at a backtracked or pulled-back point of its step, or at round k's own
  // start after a rejection), and with the same Jacobian pattern its rows
  // mean the same (the keep-out lines are re-linearized, but per waypoint),
  // so round k's multipliers are a good start for it:
  // the warm start replaces IPOPT's least-squares estimate (a factorization
  // of its own) and shortens the solve. Pushed inside the bounds by 1e-5
  // instead of IPOPT's 1e-3, like mu_init above: of the proposed run's 210
  // MUMPS factorizations on the paper scenario, 1e-3 saved 25, 1e-4 36,
  // 1e-5 40 and 1e-6 or 1e-7 no more (docs/performance.md).
  nlp_options.warm_start_push = kWarmStartPush;
  NlpResult previous;  // the last round's multipliers
  std::vector<int> previous_rows, previous_cols;  // and its Jacobian pattern
  // The buildings the path must keep out of (none over open ground).
  const std::vector<KeepOut>& keep_outs = scorer.world().keep_outs();
  double delta = options.trust_region_m;
  for (int round = 1; round <= options.max_sca_iterations; ++round) {
    rep.sca_iterations = round;
    const TrajectoryNlp nlp(scorer, current, score, delta, options.propulsion, keep_outs);
    NlpProblem problem = nlp.Problem();
    // The surrogate must equal the true Dinkelbach objective at q_k, or the
    // monotonicity argument above fails: a mismatch is a bug, not an outcome.
    const double at_k = nlp.ObjectiveAt(problem.x_start.data());
    if (std::abs(at_k - nlp.expected_objective()) > 1e-9 * (1.0 + std::abs(nlp.expected_objective()))) {
      throw std::logic_error("OptimizeTrajectory: surrogate is not tight at the current trajectory (" +
                             FieldChecker::Format(at_k) + " vs " + FieldChecker::Format(nlp.expected_objective()) +
                             ")");
    }
    // Only this call's own rounds: the plan never depends on what was
    // solved before in the process (NlpProblem::z_lower_start).
    if (options.ipopt_warm_start && previous.converged() &&
        static_cast<int>(previous.z_lower.size()) == problem.num_variables &&
        static_cast<int>(previous.lambda.size()) == problem.num_constraints &&
        previous_rows == problem.jacobian_rows && previous_cols == problem.jacobian_cols) {
      problem.z_lower_start = previous.z_lower;
      problem.z_upper_start = previous.z_upper;
      problem.lambda_start = previous.lambda;
    }
    const NlpResult result = SolveNlp(problem, nlp_options);
    ++rep.ipopt_solves;
    rep.ipopt_iterations += result.iterations;
    previous_rows = problem.jacobian_rows, previous_cols = problem.jacobian_cols;
    if (!result.converged()) {
      rep.ok = false;
      rep.status = result.ipopt_status;
      break;
    }
    previous = result;
    const Plan full = PullBackIntoLimits(s, current, WithWaypoints(current, result.x));
    const double full_move = MaxMove_m(current, full);

    // Accept the first of t = 1, 1/2, ..., 2^-kBacktracks along the step
    // that raises the objective's SEE (the blends stay within the speed
    // limits by convexity). Scoring costs ~1/100 of a solve.
    bool accepted = false;
    double gain = 0.0;
    for (int b = 0; b <= kBacktracks; ++b) {
      const double t = std::ldexp(1.0, -b);
      Plan trial = b == 0 ? full : Blend(current, full, t);
      // The keep-out lines hold for every blend (convexity); the map's own
      // check is the judge all the same (a trial it rejects counts as no gain).
      if (!keep_outs.empty() && !CollisionFree(scorer.world(), trial)) {
        gain = -1.0;
        continue;
      }
      if (options.transport_beams) TransportBeams(scorer, current, trial);
      const BoundScore trial_score = ScorePlanByBound(scorer, trial);
      const double trial_see =
          by_bound ? trial_score.see_bit_per_hz_per_j : objective.Score(trial).see_bit_per_hz_per_j;
      gain = trial_see - see;
      if (gain > 0.0) {
        current = trial;
        score = trial_score;
        see = trial_see;
        accepted = true;
        // A full step that reached the boundary: the model held that far,
        // so allow more (up to the configured radius). A backtracked one:
        // the model held only about that far.
        if (b == 0 && full_move >= 0.99 * delta) delta = std::min(2.0 * delta, options.trust_region_m);
        if (b > 0) delta = t * full_move;
        break;
      }
      if (b == 0 && gain == 0.0) break;  // nothing measurable (also: a flat surrogate must not move the path)
    }
    if (accepted && gain <= options.tolerance) break;
    if (!accepted) {
      if (gain == 0.0) break;
      // Even 2^-kBacktracks of the step lowers the SEE: the frozen array
      // gains mislead the model at this scale. Retry well inside it.
      delta = std::ldexp(std::min(delta, full_move), -(kBacktracks + 1));
      if (delta < kMinTrustRegionShare * options.trust_region_m) break;
    }
  }
  return current;
}

}  // namespace uavsec
