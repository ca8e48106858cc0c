// Over 500 lines: one NLP (RobustNlp) with its hand-derived value, gradient
// and Hessian, which change together, next to their derivation below.
#include "planners/ao/robust_block.hpp"

// Derivatives used by the NLP (the method: the header and docs/model.md).
// For a receiver at p and slot n's UAV at q with panel axes X, Y and beam w:
//   d = p - q, rho = |d|, e = d / rho, u_x = X.e, u_y = Y.e,
//   a = g(u)^H w = sum_k exp(-j pi (a_k u_x + b_k u_y)) w_k   (k = a_k ny + b_k),
//   J = c |a|^2,  c = P_J beta0 rho^-alpha F  (F: the map's factor, frozen),
//   r = log2(1 + S / (J + sigma^2)),  dr/dJ = (1/(J + sigma^2 + S) - 1/(J + sigma^2)) / ln 2.
// With A_x = sum_k a_k conj(g_k) w_k (A_y with b_k):
//   d|a|^2/du_x = 2 Re(conj(a) (-j pi) A_x), likewise u_y;
//   du_x/dq = -(X - u_x e) / rho (horizontal part), du_x/dphi_i = (dX/dphi_i).e;
//   dc/dq = c alpha e / rho;
//   d|a|^2/dRe w_k = 2 Re(conj(a) conj(g_k)), d|a|^2/dIm w_k = -2 Im(conj(a) conj(g_k)).
// The SCA surrogates replace |a|^2 by its tangent 2 Re(conj(a0) a) - |a0|^2
// (eve) and r_u by its tangent in J (user); their derivatives follow the
// same chain. dX/dphi_i comes from a central difference of ArrayOrientation
// (3 x 3 rotations: ~1e-10 absolute). The propulsion derivative dP/dv
// likewise, of PropulsionPower_w.

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/QR>

#include "models/energy.hpp"
#include "models/keep_out.hpp"
#include "models/propulsion.hpp"
#include "models/rotation.hpp"
#include "models/see_bound.hpp"
#include "planners/solvers/ipopt_nlp.hpp"

namespace uavsec {

void RobustBlockOptions::Check(const FieldChecker& c) const {
  c.AtLeast("max_rounds", max_rounds, 1);
  c.Positive("cut_tolerance_bps_per_hz", cut_tolerance_bps_per_hz);
  c.NonNegative("tolerance", tolerance);
  c.AtLeast("seed_rings", seed_rings, 0);
  c.AtLeast("seed_points_per_ring", seed_points_per_ring, 1);
  c.Positive("trust_region_m", trust_region_m);
  c.Positive("trust_region_rad", trust_region_rad);
  c.AtLeast("ipopt_max_iterations", ipopt_max_iterations, 1);
  c.Positive("ipopt_tolerance", ipopt_tolerance);
}

void RobustBlockOptions::Validate() const { ValidateByCheck("RobustBlockOptions", *this); }

namespace {

constexpr double kHalfPi = std::numbers::pi / 2.0;
// Margins that keep IPOPT's solution inside the plan checker's limits
// (PlanTolerances) although IPOPT meets constraints only to its tolerance.
constexpr double kSpeedMargin_m = 1e-7;
constexpr double kAngleMargin_rad = 1e-11;
constexpr double kBeamMargin = 1e-10;
// The epigraphs' floor [bit/s/Hz]: ln(2^t - 1) needs t > 0 (no eve rate is 0).
constexpr double kMinEpigraph = 1e-12;
// Clearance of the keep-out lines beyond the grown shapes (as the trajectory block).
constexpr double kKeepOutMargin_m = 1e-3;

// A receiver of one slot: where it stands, the BS signal it gets and the
// map's factor of its UAV link (frozen for the round).
struct Receiver {
  Eigen::Vector3d p_m;
  double signal_w{0.0};
  double factor{1.0};
};

// Slot geometry at the NLP's iterate.
struct Geometry {
  Eigen::Vector3d q;
  Eigen::Vector3d X, Y;
  Eigen::Vector3d dX[2], dY[2];  // d/dphi_x, d/dphi_z
};

Geometry MakeGeometry(const Eigen::Vector3d& q, double phi_x, double phi_y, double phi_z) {
  Geometry g;
  g.q = q;
  const Eigen::Matrix3d R = ArrayOrientation({phi_x, phi_y, phi_z});
  g.X = R.col(0), g.Y = R.col(1);
  constexpr double h = 1e-6;
  for (int i = 0; i < 2; ++i) {
    Eigen::Vector3d lo(phi_x, phi_y, phi_z), hi = lo;
    (i == 0 ? lo.x() : lo.z()) -= h;
    (i == 0 ? hi.x() : hi.z()) += h;
    const Eigen::Matrix3d Rl = ArrayOrientation(lo), Rh = ArrayOrientation(hi);
    g.dX[i] = (Rh.col(0) - Rl.col(0)) / (2 * h);
    g.dY[i] = (Rh.col(1) - Rl.col(1)) / (2 * h);
  }
  return g;
}

// A receiver's array response seen from slot geometry g, and the
// derivatives of its direction over theta = (q_x, q_y, phi_x, phi_z):
//   g_k = exp(j pi (a_k u_x + b_k u_y)),  dg_k/dtheta = j pi (a_k du_x + b_k du_y) g_k.
struct Response {
  Eigen::VectorXcd g;
  double dux[4], duy[4];
  double c{0.0};          // P_J beta0 rho^-alpha F
  double dc[4]{0, 0, 0, 0};
};

Response ResponseAt(const Geometry& geo, const Receiver& r, int nx, int ny, double jam_power_w, double beta0,
                    double alpha) {
  Response out;
  const Eigen::Vector3d d = r.p_m - geo.q;
  const double rho = d.norm();
  const Eigen::Vector3d e = d / rho;
  const double ux = geo.X.dot(e), uy = geo.Y.dot(e);
  out.g.resize(nx * ny);
  // Row times column factor: nx + ny complex exponentials instead of nx ny.
  std::complex<double> col[64];
  std::vector<std::complex<double>> col_heap;
  std::complex<double>* cb = col;
  if (ny > 64) col_heap.resize(ny), cb = col_heap.data();
  for (int ib = 0; ib < ny; ++ib) cb[ib] = std::polar(1.0, std::numbers::pi * ib * uy);
  for (int ia = 0; ia < nx; ++ia) {
    const std::complex<double> ra = std::polar(1.0, std::numbers::pi * ia * ux);
    for (int ib = 0; ib < ny; ++ib) out.g[ia * ny + ib] = ra * cb[ib];
  }
  out.c = jam_power_w * beta0 * std::pow(rho, -alpha) * r.factor;
  for (int i = 0; i < 2; ++i) {
    out.dux[i] = -(geo.X[i] - ux * e[i]) / rho, out.duy[i] = -(geo.Y[i] - uy * e[i]) / rho;
    out.dux[2 + i] = geo.dX[i].dot(e), out.duy[2 + i] = geo.dY[i].dot(e);
    out.dc[i] = out.c * alpha * e[i] / rho;
  }
  return out;
}

// a = g^H w and da/dtheta, given dw/dtheta (null: w does not move).
std::complex<double> Amplitude(const Response& r, int ny, const Eigen::VectorXcd& w, const Eigen::VectorXcd* dw,
                               std::complex<double>* da) {
  const int K = static_cast<int>(w.size());
  std::complex<double> a{0.0}, ax{0.0}, ay{0.0};
  for (int k = 0; k < K; ++k) {
    const std::complex<double> t = std::conj(r.g[k]) * w[k];
    a += t;
    ax += static_cast<double>(k / ny) * t;
    ay += static_cast<double>(k % ny) * t;
  }
  if (da) {
    const std::complex<double> mj_pi(0.0, -std::numbers::pi);
    for (int j = 0; j < 4; ++j) da[j] = mj_pi * (ax * r.dux[j] + ay * r.duy[j]) + (dw ? r.g.dot(dw[j]) : 0.0);
  }
  return a;
}

// r(J) = log2(1 + S / (J + sigma^2)) at a true jamming J >= 0, and dr/dJ.
struct RateOfJam {
  double r, d1;
};
RateOfJam Rate(double jam_w, double signal_w, double noise_w) {
  const double n0 = jam_w + noise_w;
  return {std::log2(1.0 + signal_w / n0), (1.0 / (n0 + signal_w) - 1.0 / n0) / std::numbers::ln2};
}

double Factor(const SlotScorer& scorer, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return scorer.environment() ? scorer.environment()->LinkPowerFactor(a, b) : 1.0;
}

// The beam's coordinates in a slot's own frame (the idea of
// planners/ao/beam_transport.hpp, made smooth): with e_u = g_user / |g_user|
// and B0 an orthonormal basis of its complement at the round's start,
//   w(q, phi, y) = s_u alpha e_u(q, phi) + (I - e_u e_u^H) B0 z,   y = (alpha, z),
// so |g_user^H w| = |g_user| s_u |alpha| wherever the UAV or the panel
// moves: the user's null rides along instead of breaking (the user's
// jamming-to-noise factor is ~1e6, so a fixed w would make the problem
// hopelessly ill-conditioned in q and phi). s_u = 1 / sqrt(a_u), a_u the
// user's jamming-to-noise ratio per unit |g^H w|^2 at the round's start,
// scales alpha to O(1). |w|^2 <= s_u^2 |alpha|^2 + |z|^2 (equality at the
// start), which the NLP uses for the beam's norm and transmit energy:
// conservative.
struct SlotFrame {
  double s_u{1.0};
  Eigen::MatrixXcd B0;  // K x (K - 1)
};

// Per receiver: its surrogate rate and the gradient over the slot's variables.
struct ReceiverTerm {
  double rate{0.0};
  double dq[2]{0.0, 0.0};
  double dphi[2]{0.0, 0.0};
  std::vector<double> dy;  // 2K: Re alpha, Im alpha, Re z (K - 1), Im z (K - 1)
  // The y-Hessian: outer * dJ/dy dJ/dy^T + quad * 2 (u1 u1^T + u2 u2^T),
  // u1, u2 the real layouts of b and j b, a = b^H y.
  std::vector<double> djdy;
  double outer{0.0}, quad{0.0};
  Eigen::VectorXcd b;
};

// One round's NLP: variables [q_xy of free waypoints | phi_x, phi_z of rows
// 1..N | y of rows 1..N (2K each) | t_1..t_N].
class RobustNlp {
 public:
  RobustNlp(const SlotScorer& scorer, const Plan& current, const BoundScore& score,
            const std::vector<std::vector<Receiver>>& kept, const std::vector<Receiver>& users,
            const RobustBlockOptions& o, double delta_m, double delta_rad, const std::vector<KeepOutLine>& lines)
      : scorer_(scorer), s_(scorer.scenario()), current_(current), kept_(kept), users_(users), o_(o) {
    N_ = current.num_slots();
    K_ = s_.num_ma_elements();
    dt_ = s_.dt_s();
    nq_ = o.move_positions ? 2 * (N_ - 1) : 0;
    nphi_ = o.move_angles ? 2 * N_ : 0;
    off_phi_ = nq_;
    off_w_ = off_phi_ + nphi_;
    off_t_ = off_w_ + 2 * K_ * N_;
    nvar_ = off_t_ + N_;
    rot_energy_j_ = score.ma_energy_j;
    lambda_ = score.see_bit_per_hz_per_j;
    scale_ = 1.0 / std::max(score.secrecy_bit_per_hz, 1e-6);
    BuildFrames();
    Build(delta_m, delta_rad, lines);
  }

  const NlpProblem& problem() const { return p_; }
  int off_t() const { return off_t_; }

  Plan PlanFrom(const double* x) const {
    Plan out = current_;
    const double omega[2] = {s_.ma_rotation.omega_x_rad_per_s, s_.ma_rotation.omega_z_rad_per_s};
    for (int n = 1; n <= N_; ++n) {
      PlanRow& r = out.rows[n];
      r.q_m = Q(x, n);
      if (o_.move_angles) {
        // IPOPT relaxes its rows by ~1e-8: clip each angle step to the rate
        // limit (a plan's own tolerance is 1e-9 rad) and to the box.
        const Eigen::Vector3d& prev = out.rows[n - 1].phi_rad;
        double a[2] = {x[off_phi_ + 2 * (n - 1)], x[off_phi_ + 2 * (n - 1) + 1]};
        const double p[2] = {prev.x(), prev.z()};
        for (int i = 0; i < 2; ++i) {
          const double lim = omega[i] * dt_;
          a[i] = std::clamp(std::clamp(a[i], p[i] - lim, p[i] + lim), -kHalfPi, kHalfPi);
        }
        r.phi_rad = {a[0], r.phi_rad.y(), a[1]};
      }
      r.w = Beam(Geo(x, n), n, x, nullptr);
      const double norm = r.w.norm();
      if (norm > 1.0) r.w /= norm;  // IPOPT meets its constraints only to its tolerance
    }
    return out;
  }

 private:
  bool Free(int j) const { return o_.move_positions && j >= 1 && j <= N_ - 1; }
  Eigen::Vector3d Q(const double* x, int j) const {
    Eigen::Vector3d q = current_.rows[j].q_m;
    if (Free(j)) q.x() = x[2 * (j - 1)], q.y() = x[2 * (j - 1) + 1];
    return q;
  }
  Geometry Geo(const double* x, int n) const {
    const Eigen::Vector3d& phi = current_.rows[n].phi_rad;
    if (!o_.move_angles) return MakeGeometry(Q(x, n), phi.x(), phi.y(), phi.z());
    return MakeGeometry(Q(x, n), x[off_phi_ + 2 * (n - 1)], phi.y(), x[off_phi_ + 2 * (n - 1) + 1]);
  }
  const double* Y(const double* x, int n) const { return x + off_w_ + 2 * K_ * (n - 1); }

  // e_u at geometry g, and optionally its derivatives over (q_x, q_y, phi_x, phi_z).
  Eigen::VectorXcd UserDirection(const Geometry& g, Eigen::VectorXcd* de) const {
    const Eigen::Vector3d d = s_.user.position_m - g.q;
    const double rho = d.norm();
    const Eigen::Vector3d e = d / rho;
    const double ux = g.X.dot(e), uy = g.Y.dot(e);
    Eigen::VectorXcd eu = scorer_.ma_array().Response(ux, uy) / std::sqrt(static_cast<double>(K_));
    if (de) {
      double dux[4], duy[4];
      for (int i = 0; i < 2; ++i) {
        dux[i] = -(g.X[i] - ux * e[i]) / rho, duy[i] = -(g.Y[i] - uy * e[i]) / rho;
        dux[2 + i] = g.dX[i].dot(e), duy[2 + i] = g.dY[i].dot(e);
      }
      const int ny = s_.jammer.ny;
      for (int j = 0; j < 4; ++j) {
        de[j].resize(K_);
        for (int k = 0; k < K_; ++k) {
          de[j][k] = std::complex<double>(0.0, std::numbers::pi * ((k / ny) * dux[j] + (k % ny) * duy[j])) * eu[k];
        }
      }
    }
    return eu;
  }

  // w(q, phi, y) (see SlotFrame); with dw, its derivatives over (q_x, q_y,
  // phi_x, phi_z), and *A = [s_u e_u, (I - e_u e_u^H) B0] (dw/dy as complex columns).
  Eigen::VectorXcd Beam(const Geometry& g, int n, const double* x, Eigen::VectorXcd* dw,
                        Eigen::MatrixXcd* A = nullptr) const {
    const SlotFrame& f = frames_[n - 1];
    const double* y = Y(x, n);
    const std::complex<double> alpha(y[0], y[1]);
    Eigen::VectorXcd z(K_ - 1);
    for (int j = 0; j < K_ - 1; ++j) z[j] = {y[2 + j], y[2 + K_ - 1 + j]};
    Eigen::VectorXcd de[4];
    const Eigen::VectorXcd eu = UserDirection(g, dw ? de : nullptr);
    const Eigen::VectorXcd v0 = f.B0 * z;
    const std::complex<double> beta = eu.dot(v0);  // e_u^H v0
    Eigen::VectorXcd w = f.s_u * alpha * eu + v0 - eu * beta;
    if (dw) {
      for (int j = 0; j < 4; ++j) dw[j] = f.s_u * alpha * de[j] - de[j] * beta - eu * de[j].dot(v0);
    }
    if (A) {
      A->resize(K_, K_);
      A->col(0) = f.s_u * eu;
      A->rightCols(K_ - 1) = f.B0 - eu * (eu.adjoint() * f.B0);
    }
    return w;
  }

  // The convex-in-y surrogates (see SCA in the header) of the user's rate
  // and of every kept point's rate in slot n, gradients if asked. At the
  // round's start both equal the true rates, with equal gradients.
  //   eve:  x_lin = 2 Re(conj(a0) a) - |a0|^2 <= |a|^2 (tangent of a convex
  //         function of y), a0 = g^H w(theta, y0); r_e(c x_lin) >= r_e(c |a|^2).
  //   user: r_u(J) >= r_u(J0) + r_u'(J0) (J - J0) (r_u is convex in J).
  void EvalSlot(const double* x, int n, bool grad, ReceiverTerm* user, std::vector<ReceiverTerm>* eve) const {
    const Geometry geo = Geo(x, n);
    Eigen::VectorXcd dwdt[4], dw0dt[4];
    Eigen::MatrixXcd A;
    const Eigen::VectorXcd w = Beam(geo, n, x, grad ? dwdt : nullptr, grad ? &A : nullptr);
    const Eigen::VectorXcd w0 = Beam(geo, n, x_start_.data(), grad ? dw0dt : nullptr);
    const PathLossParams& pl = s_.path_loss;
    const int ny = s_.jammer.ny;
    auto layout = [&](const Eigen::VectorXcd& v, std::vector<double>& out) {
      out.resize(2 * K_);
      for (int k = 0; k < K_; ++k) out[Re(k)] = v[k].real(), out[Im(k)] = v[k].imag();
    };
    auto fill_geo = [&](ReceiverTerm& out, const double* djdt, double d1) {
      for (int i = 0; i < 2; ++i) out.dq[i] = d1 * djdt[i], out.dphi[i] = d1 * djdt[2 + i];
    };
    {
      const Response r = ResponseAt(geo, users_[n - 1], s_.jammer.nx, ny, s_.jammer.power_w, s_.beta0(), pl.jammer_user);
      std::complex<double> da[4];
      const std::complex<double> a = Amplitude(r, ny, w, grad ? dwdt : nullptr, grad ? da : nullptr);
      const double J = r.c * std::norm(a);
      const UserStart& u0 = user_start_[n - 1];
      const double d1 = u0.d1;
      user->rate = u0.r0 + u0.d1 * (J - u0.J0);
      if (grad) {
        double djdt[4];
        for (int j = 0; j < 4; ++j) djdt[j] = r.dc[j] * std::norm(a) + r.c * 2.0 * std::real(std::conj(a) * da[j]);
        fill_geo(*user, djdt, d1);
        user->b = A.adjoint() * r.g;
        layout(2.0 * r.c * a * user->b, user->djdy);
        user->dy.resize(2 * K_);
        for (int i = 0; i < 2 * K_; ++i) user->dy[i] = d1 * user->djdy[i];
        user->outer = 0.0;
        user->quad = d1 * r.c;
      }
    }
    eve->resize(kept_[n - 1].size());
    for (std::size_t i = 0; i < kept_[n - 1].size(); ++i) {
      const Receiver& rc = kept_[n - 1][i];
      ReceiverTerm& out = (*eve)[i];
      const Response r = ResponseAt(geo, rc, s_.jammer.nx, ny, s_.jammer.power_w, s_.beta0(), pl.jammer_eve);
      std::complex<double> da[4], da0[4];
      const std::complex<double> a = Amplitude(r, ny, w, grad ? dwdt : nullptr, grad ? da : nullptr);
      const std::complex<double> a0 = Amplitude(r, ny, w0, grad ? dw0dt : nullptr, grad ? da0 : nullptr);
      const double x_lin = 2.0 * std::real(std::conj(a0) * a) - std::norm(a0);
      // The row r_e(J_lin) <= t in its log form (see Build): this term is
      // ln(J_lin + sigma^2) - ln S, concave in y; NaN outside its domain
      // (IPOPT then shortens the step).
      const double n0 = r.c * x_lin + s_.noise_eve_w();
      out.rate = n0 > 0.0 ? std::log(n0) - std::log(rc.signal_w) : std::numeric_limits<double>::quiet_NaN();
      if (!grad) continue;
      const double d1 = 1.0 / n0, d2 = -1.0 / (n0 * n0);
      double djdt[4];
      for (int j = 0; j < 4; ++j) {
        const double dx = 2.0 * std::real(std::conj(da0[j]) * a + std::conj(a0) * da[j]) -
                          2.0 * std::real(std::conj(a0) * da0[j]);
        djdt[j] = r.dc[j] * x_lin + r.c * dx;
      }
      fill_geo(out, djdt, d1);
      out.b = A.adjoint() * r.g;
      layout(2.0 * r.c * a0 * out.b, out.djdy);
      out.dy.resize(2 * K_);
      for (int k = 0; k < 2 * K_; ++k) out.dy[k] = d1 * out.djdy[k];
      out.outer = d2;
      out.quad = 0.0;
    }
  }

  // The true rate at a kept point (the epigraph's start).
  double TrueRate(const double* x, int n, const Receiver& rc) const {
    const Geometry geo = Geo(x, n);
    const Eigen::VectorXcd w = Beam(geo, n, x, nullptr);
    const Response r = ResponseAt(geo, rc, s_.jammer.nx, s_.jammer.ny, s_.jammer.power_w, s_.beta0(), s_.path_loss.jammer_eve);
    return Rate(r.c * std::norm(Amplitude(r, s_.jammer.ny, w, nullptr, nullptr)), rc.signal_w, s_.noise_eve_w()).r;
  }

  // Every slot's terms at x, cached (IPOPT asks for f, grad f, g and the
  // Jacobian at the same x one after another).
  const std::vector<std::pair<ReceiverTerm, std::vector<ReceiverTerm>>>& Terms(const double* x, bool grad) const {
    const bool same = cache_valid_ && std::equal(x, x + nvar_, cache_x_.begin());
    if (same && (cache_grad_ || !grad)) return cache_;
    cache_x_.assign(x, x + nvar_);
    cache_.resize(N_);
    for (int n = 1; n <= N_; ++n) EvalSlot(x, n, grad, &cache_[n - 1].first, &cache_[n - 1].second);
    cache_valid_ = true;
    cache_grad_ = grad;
    return cache_;
  }

  double NormSq(const double* x, int n) const {
    const double* y = Y(x, n);
    const double s = frames_[n - 1].s_u;
    double out = s * s * (y[0] * y[0] + y[1] * y[1]);
    for (int i = 2; i < 2 * K_; ++i) out += y[i] * y[i];
    return out;
  }

  // Numerator sum dt (r_u - t) and energy, with gradients (if dnum).
  void Ratio(const double* x, double* num, double* energy, std::vector<double>* dnum, std::vector<double>* de) const {
    const auto& terms = Terms(x, dnum != nullptr);
    *num = 0.0;
    *energy = rot_energy_j_;
    if (dnum) dnum->assign(nvar_, 0.0), de->assign(nvar_, 0.0);
    for (int n = 1; n <= N_; ++n) {
      const ReceiverTerm& ru = terms[n - 1].first;
      // [r_u - t]^+ is replaced by r_u - t in every slot, also a minorant
      // of max(0, .). Counting a slot without secrecy as 0 instead (the
      // other minorant) abandons it: measured, the worst-case SEE of two
      // test scenarios fell by 6 and 21 %, as those slots never recovered.
      *num += dt_ * (ru.rate - x[off_t_ + n - 1]);
      *energy += s_.jammer.power_w * NormSq(x, n) * dt_;
      const Eigen::Vector3d step = Q(x, n) - Q(x, n - 1);
      const double len = step.norm();
      const double v = len / dt_;
      *energy += PropulsionPower_w(s_.propulsion, v) * dt_;
      if (!dnum) continue;
      const int oy = off_w_ + 2 * K_ * (n - 1);
      const double s = frames_[n - 1].s_u;
      const double* y = Y(x, n);
      for (int i = 0; i < 2 * K_; ++i) {
        (*dnum)[oy + i] = dt_ * ru.dy[i];
        (*de)[oy + i] = 2.0 * s_.jammer.power_w * dt_ * y[i] * (i < 2 ? s * s : 1.0);
      }
      (*dnum)[off_t_ + n - 1] = -dt_;
      if (Free(n)) (*dnum)[2 * (n - 1)] += dt_ * ru.dq[0], (*dnum)[2 * (n - 1) + 1] += dt_ * ru.dq[1];
      if (o_.move_angles) {
        (*dnum)[off_phi_ + 2 * (n - 1)] += dt_ * ru.dphi[0];
        (*dnum)[off_phi_ + 2 * (n - 1) + 1] += dt_ * ru.dphi[1];
      }
      if (len <= 0.0) continue;
      const double h = 1e-5;
      const double vc = std::max(v, h);
      const double dpdv = (PropulsionPower_w(s_.propulsion, vc + h) - PropulsionPower_w(s_.propulsion, vc - h)) / (2 * h);
      // d(P(v) dt)/dq_n = dP/dv * step / |step| (dt cancels).
      for (int i = 0; i < 2; ++i) {
        if (Free(n)) (*de)[2 * (n - 1) + i] += dpdv * step[i] / len;
        if (Free(n - 1)) (*de)[2 * (n - 2) + i] -= dpdv * step[i] / len;
      }
    }
  }

  void BuildFrames() {
    frames_.resize(N_);
    for (int n = 1; n <= N_; ++n) {
      const PlanRow& r = current_.rows[n];
      const Geometry g = MakeGeometry(r.q_m, r.phi_rad.x(), r.phi_rad.y(), r.phi_rad.z());
      const Eigen::VectorXcd eu = UserDirection(g, nullptr);
      // An orthonormal basis of e_u's complement: the last K - 1 columns of
      // a unitary Q whose first column is e_u (Householder QR of [e_u]).
      const Eigen::MatrixXcd Qm = Eigen::HouseholderQR<Eigen::MatrixXcd>(eu).householderQ();
      SlotFrame& f = frames_[n - 1];
      f.B0 = Qm.rightCols(K_ - 1);
      const double d = (s_.user.position_m - r.q_m).norm();
      const double a_u = s_.jammer.power_w * s_.beta0() * std::pow(d, -s_.path_loss.jammer_user) * K_ *
                         users_[n - 1].factor / s_.noise_user_w();
      f.s_u = 1.0 / std::sqrt(std::max(a_u, 1.0));
    }
  }

  void Build(double delta_m, double delta_rad, const std::vector<KeepOutLine>& lines) {
    p_.num_variables = nvar_;
    p_.x_lower.assign(nvar_, -kNlpInfinity);
    p_.x_upper.assign(nvar_, kNlpInfinity);
    p_.x_start.assign(nvar_, 0.0);
    for (int j = 1; j <= N_ - 1 && o_.move_positions; ++j) {
      for (int i = 0; i < 2; ++i) {
        const double c = current_.rows[j].q_m[i];
        p_.x_start[2 * (j - 1) + i] = c;
        p_.x_lower[2 * (j - 1) + i] = c - delta_m;
        p_.x_upper[2 * (j - 1) + i] = c + delta_m;
      }
    }
    for (int n = 1; n <= N_ && o_.move_angles; ++n) {
      const double c[2] = {current_.rows[n].phi_rad.x(), current_.rows[n].phi_rad.z()};
      for (int i = 0; i < 2; ++i) {
        const int v = off_phi_ + 2 * (n - 1) + i;
        p_.x_start[v] = c[i];
        p_.x_lower[v] = std::max(-kHalfPi, c[i] - delta_rad);
        p_.x_upper[v] = std::min(kHalfPi, c[i] + delta_rad);
      }
    }
    for (int n = 1; n <= N_; ++n) {
      // y of the current beam: alpha = e_u^H w / s_u, z = B0^H w (exact: [e_u, B0] is unitary).
      const PlanRow& r = current_.rows[n];
      const Geometry g = MakeGeometry(r.q_m, r.phi_rad.x(), r.phi_rad.y(), r.phi_rad.z());
      const Eigen::VectorXcd eu = UserDirection(g, nullptr);
      const SlotFrame& f = frames_[n - 1];
      const std::complex<double> alpha = eu.dot(r.w) / f.s_u;
      const Eigen::VectorXcd z = f.B0.adjoint() * r.w;
      const int v = off_w_ + 2 * K_ * (n - 1);
      p_.x_start[v] = alpha.real(), p_.x_start[v + 1] = alpha.imag();
      for (int j = 0; j < K_ - 1; ++j) p_.x_start[v + 2 + j] = z[j].real(), p_.x_start[v + 2 + K_ - 1 + j] = z[j].imag();
      // No bounds on y: the norm row bounds it, and a box would only add
      // barrier terms that pull the start off its (good) point.
    }
    // The SCA's expansion point: the round's start, and the user's rate there.
    x_start_ = p_.x_start;
    user_start_.resize(N_);
    for (int n = 1; n <= N_; ++n) {
      const Geometry geo = Geo(x_start_.data(), n);
      const Eigen::VectorXcd w = Beam(geo, n, x_start_.data(), nullptr);
      const Response r = ResponseAt(geo, users_[n - 1], s_.jammer.nx, s_.jammer.ny, s_.jammer.power_w, s_.beta0(),
                                    s_.path_loss.jammer_user);
      UserStart& u = user_start_[n - 1];
      u.J0 = r.c * std::norm(Amplitude(r, s_.jammer.ny, w, nullptr, nullptr));
      const RateOfJam rr = Rate(u.J0, users_[n - 1].signal_w, s_.noise_user_w());
      u.r0 = rr.r, u.d1 = rr.d1;
    }
    // Epigraphs start at the kept points' current maximum (a feasible start).
    {
      for (int n = 1; n <= N_; ++n) {
        double t = 0.0;
        for (const Receiver& r : kept_[n - 1]) t = std::max(t, TrueRate(p_.x_start.data(), n, r));
        p_.x_start[off_t_ + n - 1] = t * (1.0 + 1e-9) + 1e-12;
        p_.x_lower[off_t_ + n - 1] = kMinEpigraph;
      }
    }

    // Rows: kept points by slot, beam norms, speeds, angle rates, keep-out lines.
    auto add_row = [&](double lo, double hi) {
      p_.g_lower.push_back(lo), p_.g_upper.push_back(hi);
      return static_cast<int>(p_.g_lower.size()) - 1;
    };
    auto nz = [&](int row, int col) { p_.jacobian_rows.push_back(row), p_.jacobian_cols.push_back(col); };
    kept_row0_ = 0;
    for (int n = 1; n <= N_; ++n) {
      for (std::size_t r = 0; r < kept_[n - 1].size(); ++r) {
        // r_e <= t  <=>  ln(J + sigma^2) + ln(2^t - 1) - ln S >= 0: the same
        // set, but a concave row (well scaled: logs of the jamming, which
        // spans 1e0 to 1e6 noise powers) instead of r_e's needle-sharp curvature.
        const int row = add_row(0.0, kNlpInfinity);
        if (Free(n)) nz(row, 2 * (n - 1)), nz(row, 2 * (n - 1) + 1);
        if (o_.move_angles) nz(row, off_phi_ + 2 * (n - 1)), nz(row, off_phi_ + 2 * (n - 1) + 1);
        for (int i = 0; i < 2 * K_; ++i) nz(row, off_w_ + 2 * K_ * (n - 1) + i);
        nz(row, off_t_ + n - 1);
      }
    }
    norm_row0_ = static_cast<int>(p_.g_lower.size());
    for (int n = 1; n <= N_; ++n) {
      const int row = add_row(-kNlpInfinity, 1.0 - kBeamMargin);
      for (int i = 0; i < 2 * K_; ++i) nz(row, off_w_ + 2 * K_ * (n - 1) + i);
    }
    const double step_max = s_.mission.max_speed_mps * dt_ - kSpeedMargin_m;
    speed_row0_ = static_cast<int>(p_.g_lower.size());
    if (o_.move_positions) {
      for (int n = 1; n <= N_; ++n) {
        // Never tighter than the input's own step (round-off may make it a little longer).
        const double cur = (current_.rows[n].q_m - current_.rows[n - 1].q_m).norm();
        const double lim = std::max(step_max, cur);
        const int row = add_row(-kNlpInfinity, lim * lim);
        if (Free(n - 1)) nz(row, 2 * (n - 2)), nz(row, 2 * (n - 2) + 1);
        if (Free(n)) nz(row, 2 * (n - 1)), nz(row, 2 * (n - 1) + 1);
      }
    }
    if (o_.move_angles) {
      const double omega[2] = {s_.ma_rotation.omega_x_rad_per_s, s_.ma_rotation.omega_z_rad_per_s};
      const Eigen::Vector3d& phi0 = current_.rows[0].phi_rad;
      for (int n = 1; n <= N_; ++n) {
        for (int i = 0; i < 2; ++i) {
          const double lim = omega[i] * dt_ - kAngleMargin_rad;
          const double base = n == 1 ? (i == 0 ? phi0.x() : phi0.z()) : 0.0;
          const int row = add_row(base - lim, base + lim);
          nz(row, off_phi_ + 2 * (n - 1) + i);
          if (n >= 2) nz(row, off_phi_ + 2 * (n - 2) + i);
        }
      }
    }
    for (const KeepOutLine& l : lines) {
      if (!Free(l.waypoint)) continue;
      const int row = add_row(l.lower, kNlpInfinity);
      nz(row, 2 * (l.waypoint - 1)), nz(row, 2 * (l.waypoint - 1) + 1);
      lines_.push_back(l);
    }
    p_.num_constraints = static_cast<int>(p_.g_lower.size());

    // Dinkelbach: maximize (secrecy - lambda energy), which is > 0 exactly
    // where the model's SEE beats lambda; separable over slots, so the
    // Hessian is block diagonal but for consecutive waypoints.
    p_.objective = [this](const double* x) {
      double num, e;
      Ratio(x, &num, &e, nullptr, nullptr);
      return -scale_ * (num - lambda_ * e);
    };
    p_.gradient = [this](const double* x, double* grad) {
      double num, e;
      std::vector<double> dn, de;
      Ratio(x, &num, &e, &dn, &de);
      for (int i = 0; i < nvar_; ++i) grad[i] = -scale_ * (dn[i] - lambda_ * de[i]);
    };
    BuildHessian();
    p_.constraints = [this](const double* x, double* g) { Constraints(x, g, nullptr); };
    p_.jacobian = [this](const double* x, double* values) { Constraints(x, nullptr, values); };
  }

  void BuildHessian() {
    local_.resize(N_);
    for (int n = 1; n <= N_; ++n) {
      std::vector<int>& L = local_[n - 1];
      if (Free(n)) L.push_back(2 * (n - 1)), L.push_back(2 * (n - 1) + 1);
      if (o_.move_angles) L.push_back(off_phi_ + 2 * (n - 1)), L.push_back(off_phi_ + 2 * (n - 1) + 1);
      for (int i = 0; i < 2 * K_; ++i) L.push_back(off_w_ + 2 * K_ * (n - 1) + i);
      tri_pos_.push_back(static_cast<int>(p_.hessian_rows.size()));
      for (std::size_t a = 0; a < L.size(); ++a) {
        for (std::size_t b = 0; b <= a; ++b) p_.hessian_rows.push_back(L[a]), p_.hessian_cols.push_back(L[b]);
      }
      t_pos_.push_back(static_cast<int>(p_.hessian_rows.size()));
      p_.hessian_rows.push_back(off_t_ + n - 1), p_.hessian_cols.push_back(off_t_ + n - 1);
      cross_pos_.push_back(static_cast<int>(p_.hessian_rows.size()));
      if (Free(n) && Free(n - 1)) {
        for (int a = 0; a < 2; ++a) {
          for (int b = 0; b < 2; ++b) p_.hessian_rows.push_back(2 * (n - 1) + a), p_.hessian_cols.push_back(2 * (n - 2) + b);
        }
      }
    }
    p_.hessian = [this](const double* x, double sigma, const double* lambda, double* values) {
      Hessian(x, sigma, lambda, values);
    };
  }

  // The slot's receivers' gradients over its local variables, weighted.
  void WeightedGradient(int n, const ReceiverTerm& user, const std::vector<ReceiverTerm>& eve, double w_user,
                        const double* w_eve, int ng, std::vector<double>& out) const {
    out.assign(ng + 2 * K_, 0.0);
    auto add = [&](const ReceiverTerm& r, double w) {
      int k = 0;
      if (Free(n)) out[k++] += w * r.dq[0], out[k++] += w * r.dq[1];
      if (o_.move_angles) out[k++] += w * r.dphi[0], out[k++] += w * r.dphi[1];
      for (int i = 0; i < 2 * K_; ++i) out[ng + i] += w * r.dy[i];
    };
    add(user, w_user);
    for (std::size_t i = 0; i < eve.size(); ++i) add(eve[i], w_eve[i]);
  }

  // sigma grad^2 f + sum lambda_i grad^2 g_i: analytic in y (a receiver's
  // rate is r(c |b^H y|^2)); the columns of the geometry variables by forward
  // differences of the analytic gradient; propulsion and speed rows exact.
  void Hessian(const double* x, double sigma, const double* lambda, double* values) const {
    std::fill(values, values + p_.hessian_rows.size(), 0.0);
    const auto& terms = Terms(x, true);
    int row = kept_row0_;
    for (int n = 1; n <= N_; ++n) {
      const std::vector<int>& L = local_[n - 1];
      const int nl = static_cast<int>(L.size());
      const int ng = nl - 2 * K_;
      Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nl, nl);
      const ReceiverTerm& user = terms[n - 1].first;
      const std::vector<ReceiverTerm>& eve = terms[n - 1].second;
      const double w_user = -sigma * scale_ * dt_;
      const double* w_eve = lambda + row;
      auto add_y = [&](const ReceiverTerm& r, double w) {
        if (w == 0.0) return;
        auto Hy = H.bottomRightCorner(2 * K_, 2 * K_);
        if (r.outer != 0.0) {
          const Eigen::Map<const Eigen::VectorXd> gj(r.djdy.data(), 2 * K_);
          Hy += (w * r.outer) * gj * gj.transpose();
        }
        if (r.quad != 0.0) {
          Eigen::VectorXd u1(2 * K_), u2(2 * K_);
          for (int k = 0; k < K_; ++k) {
            u1[Re(k)] = r.b[k].real(), u1[Im(k)] = r.b[k].imag();
            u2[Re(k)] = -r.b[k].imag(), u2[Im(k)] = r.b[k].real();
          }
          Hy += (2.0 * w * r.quad) * (u1 * u1.transpose() + u2 * u2.transpose());
        }
      };
      add_y(user, w_user);
      for (std::size_t i = 0; i < eve.size(); ++i) add_y(eve[i], w_eve[i]);
      const double s2 = frames_[n - 1].s_u * frames_[n - 1].s_u;
      const double cn = 2.0 * (sigma * scale_ * lambda_ * s_.jammer.power_w * dt_ + lambda[norm_row0_ + n - 1]);
      for (int i = 0; i < 2 * K_; ++i) H(ng + i, ng + i) += cn * (i < 2 ? s2 : 1.0);
      if (ng > 0) {
        std::vector<double> xp(x, x + nvar_);
        std::vector<double> gp, gm;
        ReceiverTerm u;
        std::vector<ReceiverTerm> e;
        // Forward differences: one gradient per column (the Hessian only
        // steers IPOPT's steps; half the cost of central ones).
        WeightedGradient(n, user, eve, w_user, w_eve, ng, gm);
        for (int j = 0; j < ng; ++j) {
          const double h = L[j] < off_phi_ ? 1e-6 : 1e-7;
          xp[L[j]] = x[L[j]] + h;
          EvalSlot(xp.data(), n, true, &u, &e);
          WeightedGradient(n, u, e, w_user, w_eve, ng, gp);
          xp[L[j]] = x[L[j]];
          for (int r = j; r < nl; ++r) H(r, j) = (gp[r] - gm[r]) / h;
        }
      }
      int k = tri_pos_[n - 1];
      for (int a = 0; a < nl; ++a) {
        for (int b = 0; b <= a; ++b) values[k++] = H(a, b);
      }
      // d2/dt2 ln(2^t - 1) = -(ln 2)^2 2^t / (2^t - 1)^2, on every kept row.
      const double em1 = std::expm1(x[off_t_ + n - 1] * std::numbers::ln2);
      double lam_sum = 0.0;
      for (std::size_t i = 0; i < eve.size(); ++i) lam_sum += w_eve[i];
      values[t_pos_[n - 1]] = -lam_sum * std::numbers::ln2 * std::numbers::ln2 * (em1 + 1.0) / (em1 * em1);
      row += static_cast<int>(eve.size());
    }
    if (!o_.move_positions) return;
    for (int n = 1; n <= N_; ++n) {
      const Eigen::Vector3d step = Q(x, n) - Q(x, n - 1);
      const Eigen::Vector2d d(step.x(), step.y());
      const double len = step.norm();
      Eigen::Matrix2d H2 = 2.0 * lambda[speed_row0_ + n - 1] * Eigen::Matrix2d::Identity();
      if (len > 1e-9) {
        const double v = len / dt_, h = 1e-4;
        const double vc = std::max(v, h);
        auto P = [&](double vv) { return PropulsionPower_w(s_.propulsion, vv); };
        const double p1 = (P(vc + h) - P(vc - h)) / (2 * h);
        const double p2 = (P(vc + h) - 2.0 * P(vc) + P(vc - h)) / (h * h);
        const Eigen::Vector2d u = d / len;
        // d2 P(|d| / dt) dt / dd2, times the objective's sigma scale lambda.
        const Eigen::Matrix2d hp = p2 / dt_ * u * u.transpose() + p1 / len * (Eigen::Matrix2d::Identity() - u * u.transpose());
        H2 += sigma * scale_ * lambda_ * hp;
      }
      auto put_diag = [&](int j) {
        const int pos = tri_pos_[j - 1];  // q_j is the slot's first local pair
        values[pos] += H2(0, 0), values[pos + 1] += H2(1, 0), values[pos + 2] += H2(1, 1);
      };
      if (Free(n)) put_diag(n);
      if (Free(n - 1)) put_diag(n - 1);
      if (Free(n) && Free(n - 1)) {
        const int pos = cross_pos_[n - 1];
        values[pos] -= H2(0, 0), values[pos + 1] -= H2(0, 1), values[pos + 2] -= H2(1, 0), values[pos + 3] -= H2(1, 1);
      }
    }
  }

  // y's real layout: complex coordinate k (0 = alpha, 1.. = z) at Re(k), Im(k).
  int Re(int k) const { return k == 0 ? 0 : 2 + (k - 1); }
  int Im(int k) const { return k == 0 ? 1 : 2 + K_ - 1 + (k - 1); }

  // Constraint values (g) or Jacobian values (in the order Build listed them).
  void Constraints(const double* x, double* g, double* jac) const {
    const auto& terms = Terms(x, jac != nullptr);
    int row = 0;
    std::size_t k = 0;
    for (int n = 1; n <= N_; ++n) {
      const double t = x[off_t_ + n - 1];
      const double em1 = std::expm1(t * std::numbers::ln2);  // 2^t - 1
      for (const ReceiverTerm& e : terms[n - 1].second) {
        if (g) g[row] = e.rate + std::log(em1);
        if (jac) {
          if (Free(n)) jac[k++] = e.dq[0], jac[k++] = e.dq[1];
          if (o_.move_angles) jac[k++] = e.dphi[0], jac[k++] = e.dphi[1];
          for (int i = 0; i < 2 * K_; ++i) jac[k++] = e.dy[i];
          jac[k++] = std::numbers::ln2 * (em1 + 1.0) / em1;
        }
        ++row;
      }
    }
    for (int n = 1; n <= N_; ++n) {
      if (g) g[row] = NormSq(x, n);
      if (jac) {
        const double* y = Y(x, n);
        const double s = frames_[n - 1].s_u;
        for (int i = 0; i < 2 * K_; ++i) jac[k++] = 2.0 * y[i] * (i < 2 ? s * s : 1.0);
      }
      ++row;
    }
    if (o_.move_positions) {
      for (int n = 1; n <= N_; ++n) {
        const Eigen::Vector3d step = Q(x, n) - Q(x, n - 1);
        if (g) g[row] = step.squaredNorm();
        if (jac) {
          if (Free(n - 1)) jac[k++] = -2.0 * step.x(), jac[k++] = -2.0 * step.y();
          if (Free(n)) jac[k++] = 2.0 * step.x(), jac[k++] = 2.0 * step.y();
        }
        ++row;
      }
    }
    if (o_.move_angles) {
      for (int n = 1; n <= N_; ++n) {
        for (int i = 0; i < 2; ++i) {
          if (g) g[row] = x[off_phi_ + 2 * (n - 1) + i] - (n >= 2 ? x[off_phi_ + 2 * (n - 2) + i] : 0.0);
          if (jac) {
            jac[k++] = 1.0;
            if (n >= 2) jac[k++] = -1.0;
          }
          ++row;
        }
      }
    }
    for (const KeepOutLine& l : lines_) {
      if (g) g[row] = l.normal.x() * x[2 * (l.waypoint - 1)] + l.normal.y() * x[2 * (l.waypoint - 1) + 1];
      if (jac) jac[k++] = l.normal.x(), jac[k++] = l.normal.y();
      ++row;
    }
  }

  const SlotScorer& scorer_;
  const Scenario& s_;
  const Plan& current_;
  const std::vector<std::vector<Receiver>>& kept_;
  const std::vector<Receiver>& users_;
  const RobustBlockOptions& o_;
  int N_{0}, K_{0};
  double dt_{0.0};
  int nq_{0}, nphi_{0}, off_phi_{0}, off_w_{0}, off_t_{0}, nvar_{0};
  double rot_energy_j_{0.0};
  double lambda_{0.0};  // Dinkelbach's lambda: the current plan's worst-case SEE
  double scale_{1.0};   // 1 / its secrecy [Hz/bit]: the objective is O(1)
  // Hessian bookkeeping: slot n's local variables (global indices, sorted),
  // where its lower triangle starts in the values, and the (q_n, q_{n-1}) block.
  std::vector<std::vector<int>> local_;
  std::vector<int> tri_pos_, t_pos_, cross_pos_;
  int kept_row0_{0}, norm_row0_{0}, speed_row0_{0};
  std::vector<SlotFrame> frames_;
  struct UserStart {
    double J0{0.0}, r0{0.0}, d1{0.0};
  };
  std::vector<UserStart> user_start_;
  std::vector<double> x_start_;
  std::vector<KeepOutLine> lines_;
  NlpProblem p_;
  mutable bool cache_valid_{false}, cache_grad_{false};
  mutable std::vector<double> cache_x_;
  mutable std::vector<std::pair<ReceiverTerm, std::vector<ReceiverTerm>>> cache_;
};

// The round's receivers of every slot: the user and the eve points
// points[n - 1], with the map's factors of their UAV links at `plan`.
void BuildReceivers(const SlotScorer& scorer, const Plan& plan, const std::vector<std::vector<Eigen::Vector2d>>& points,
                    std::vector<Receiver>* users, std::vector<std::vector<Receiver>>* receivers) {
  const Scenario& s = scorer.scenario();
  const int N = plan.num_slots();
  users->assign(N, {});
  receivers->assign(N, {});
  for (int n = 1; n <= N; ++n) {
    const Eigen::Vector3d& q = plan.rows[n].q_m;
    (*users)[n - 1] = {s.user.position_m, scorer.BoundBudget(q, plan.rows[n].phi_rad).bs_signal_user_w,
                       Factor(scorer, q, s.user.position_m)};
    for (const Eigen::Vector2d& p : points[n - 1]) {
      const Eigen::Vector3d p3(p.x(), p.y(), 0.0);
      (*receivers)[n - 1].push_back({p3, scorer.EveSignal_w(p.x(), p.y()), Factor(scorer, q, p3)});
    }
  }
}

bool SameSpot(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return (a - b).norm() <= 1e-9; }

}  // namespace

Plan OptimizeRobust(const SlotScorer& scorer, const Plan& plan, const RobustBlockOptions& options,
                    PlanObjective& objective, RobustBlockReport* report, RobustCuts* cuts) {
  options.Validate();
  if (objective.kind() != ObjectiveKind::kWorst) {
    throw std::logic_error("OptimizeRobust: the objective must be the worst case (objective=worst)");
  }
  const Scenario& s = scorer.scenario();
  {
    const std::vector<PlanViolation> bad = FindPlanViolations(scorer.world(), plan);
    if (!bad.empty()) throw std::logic_error("OptimizeRobust: input plan is invalid:\n" + FormatViolations(bad));
  }
  RobustBlockReport local;
  RobustBlockReport& rep = report ? *report : local;
  rep = {};
  const int N = plan.num_slots();
  const Eigen::Vector2d centre = s.eve.nominal_position_m.head<2>();
  const double eps = s.eve.radius_m;

  // Each slot's kept points: a polar seed of the disk, then the cuts.
  RobustCuts local_cuts;
  RobustCuts& pool = cuts ? *cuts : local_cuts;
  if (static_cast<int>(pool.points.size()) != N) {
    std::vector<Eigen::Vector2d> seed{centre};
    for (int i = 1; i <= options.seed_rings; ++i) {
      const int m = i * options.seed_points_per_ring;
      for (int j = 0; j < m; ++j) {
        const double a = 2.0 * std::numbers::pi * (j + 0.5 * (i % 2)) / m;
        seed.push_back(centre + eps * i / options.seed_rings * Eigen::Vector2d(std::cos(a), std::sin(a)));
      }
    }
    pool.points.assign(N, seed);
  }
  std::vector<std::vector<Eigen::Vector2d>>& kept = pool.points;
  auto add_cut = [&](int n, const Eigen::Vector2d& p) {
    for (const Eigen::Vector2d& q : kept[n]) {
      if (SameSpot(p, q)) return false;
    }
    kept[n].push_back(p);
    return true;
  };


  Plan current = plan;
  BoundScore score = objective.Score(current);
  for (int n = 0; n < N; ++n) {
    add_cut(n, objective.last_eve_positions_m()[n]);
    for (const Eigen::Vector2d& p : objective.last_hot_spots_m()[n]) add_cut(n, p);
  }
  rep.see_initial_bit_per_hz_per_j = score.see_bit_per_hz_per_j;

  const std::vector<KeepOut> keep_outs = options.move_positions ? scorer.world().keep_outs() : std::vector<KeepOut>{};
  double delta_m = options.trust_region_m, delta_rad = options.trust_region_rad;
  NlpOptions nlp_options;
  nlp_options.exact_hessian = true;
  nlp_options.max_iterations = options.ipopt_max_iterations;
  nlp_options.tolerance = options.ipopt_tolerance;
  nlp_options.mumps_mem_percent = 5;
  // The start is feasible and near a local optimum of the round's model:
  // a small barrier keeps IPOPT from first walking to the analytic centre.
  nlp_options.mu_init = 1e-4;
  rep.status = "ok";

  int failures = 0, failed_solves = 0;
  std::string last_failure;
  for (int round = 1; round <= options.max_rounds; ++round) {
    // The receivers of this round, with the map's factors at the current plan.
    std::vector<std::vector<Receiver>> receivers;
    std::vector<Receiver> users;
    BuildReceivers(scorer, current, kept, &users, &receivers);
    std::vector<KeepOutLine> lines;
    if (!keep_outs.empty()) {
      std::vector<Eigen::Vector2d> path;
      for (const PlanRow& r : current.rows) path.push_back(r.q_m.head<2>());
      lines = SeparatingLines(keep_outs, path, std::sqrt(2.0) * delta_m + kKeepOutMargin_m, kKeepOutMargin_m);
    }
    const RobustNlp nlp(scorer, current, score, receivers, users, options, delta_m, delta_rad, lines);
    const NlpResult res = SolveNlp(nlp.problem(), nlp_options);
    ++rep.rounds;
    if (!res.converged()) {
      rep.ok = false;
      ++failed_solves;
      last_failure = res.ipopt_status;
    }
    Plan candidate = nlp.PlanFrom(res.x.data());
    double gain = -1.0;
    int added = 0;
    const bool valid = FindPlanViolations(scorer.world(), candidate).empty() &&
                       (keep_outs.empty() || !FirstPathCollision(scorer.world(), [&] {
                         std::vector<Eigen::Vector3d> path;
                         for (const PlanRow& r : candidate.rows) path.push_back(r.q_m);
                         return path;
                       }()).has_value());
    if (valid) {
      const BoundScore cand = objective.Score(candidate);
      for (int n = 1; n <= N; ++n) {
        const double t = res.x[nlp.off_t() + n - 1] + options.cut_tolerance_bps_per_hz;
        if (cand.slots[n - 1].rate_eve_bound_bps_per_hz <= t) continue;
        added += add_cut(n - 1, objective.last_eve_positions_m()[n - 1]);
        // The search's other peaks above the epigraph: several nulls per round.
        const PlanRow& row = candidate.rows[n];
        const SlotState st = scorer.PrepareSlot(row.q_m, row.phi_rad, row.w);
        for (const Eigen::Vector2d& p : objective.last_hot_spots_m()[n - 1]) {
          if (scorer.EveRate_bps_per_hz(st, p.x(), p.y()) > t) added += add_cut(n - 1, p);
        }
      }
      gain = cand.see_bit_per_hz_per_j - score.see_bit_per_hz_per_j;
      if (gain > 0.0) {
        current = std::move(candidate);
        score = cand;
        ++rep.accepted;
      }
    }
    if (added == 0 && gain <= options.tolerance * score.see_bit_per_hz_per_j) {
      // The model was right about the points it kept and gained (almost)
      // nothing. With the geometry fixed the next round would be the same
      // problem: done. Otherwise what the model holds fixed (the map's
      // factors, the rotation energy) misled it: a smaller step is more
      // faithful (the region does not grow back within a call).
      if (!options.move_positions && !options.move_angles) break;
      delta_m *= 0.5, delta_rad *= 0.5;
      if (delta_m < 1e-3 * options.trust_region_m) break;
    }
    // A failed solve (IPOPT's iteration cap, a restoration failure) is
    // reported; its iterate still counts if the oracle finds it better, and
    // its cuts are kept. Three failures in a row end the block.
    failures = res.converged() ? 0 : failures + 1;
    if (failures == 3) break;
  }
  if (!rep.ok) {
    rep.status = std::to_string(failed_solves) + " of " + std::to_string(rep.rounds) + " IPOPT solves failed (last: " +
                 last_failure + ")";
  }
  rep.see_final_bit_per_hz_per_j = score.see_bit_per_hz_per_j;
  for (const auto& k : kept) rep.kept_points += static_cast<int>(k.size());
  return current;
}

RobustDerivativeErrors RobustNlpDerivativeErrors(const SlotScorer& scorer, const Plan& plan,
                                                 const RobustBlockOptions& options) {
  options.Validate();
  WorstObjective objective(scorer);
  const BoundScore score = objective.Score(plan);
  const int N = plan.num_slots();
  // Kept points: the worst point and the search's other peaks of every slot.
  std::vector<std::vector<Eigen::Vector2d>> points(N);
  for (int n = 1; n <= N; ++n) {
    points[n - 1] = objective.last_hot_spots_m()[n - 1];
    points[n - 1].push_back(objective.last_eve_positions_m()[n - 1]);
  }
  std::vector<std::vector<Receiver>> receivers;
  std::vector<Receiver> users;
  BuildReceivers(scorer, plan, points, &users, &receivers);
  const RobustNlp nlp(scorer, plan, score, receivers, users, options, options.trust_region_m, options.trust_region_rad, {});
  const NlpProblem& P = nlp.problem();
  const int nv = P.num_variables;
  RobustDerivativeErrors out;
  // At the round's start (where the SCA's expansion terms cancel) and at a
  // point away from it (where they do not): every variable moved by a
  // deterministic few per cent of its scale, inside the bounds.
  for (const double away : {0.0, 1.0}) {
  std::vector<double> x = P.x_start;
  for (int v = 0; v < nv; ++v) {
    const double scale = v < 2 * (plan.num_slots() - 1) && options.move_positions ? 0.5 : 0.01;
    x[v] = std::clamp(x[v] + away * scale * std::sin(1.0 + 0.7 * v), P.x_lower[v], P.x_upper[v]);
  }
  std::vector<double> grad(nv), jac(P.jacobian_rows.size()), gp(P.num_constraints), gm(P.num_constraints);
  P.gradient(x.data(), grad.data());
  P.jacobian(x.data(), jac.data());
  std::vector<double> lambda(P.num_constraints, 0.01), hess(P.hessian_rows.size());
  P.hessian(x.data(), 1.0, lambda.data(), hess.data());
  auto lagrangian_gradient = [&](const std::vector<double>& at) {
    std::vector<double> g(nv), j(P.jacobian_rows.size());
    P.gradient(at.data(), g.data());
    P.jacobian(at.data(), j.data());
    for (std::size_t e = 0; e < j.size(); ++e) g[P.jacobian_cols[e]] += lambda[P.jacobian_rows[e]] * j[e];
    return g;
  };
  // The gradient's error relative to its largest entry (an entry near 0 is
  // all round-off), the Jacobian's and Hessian's to each column's largest;
  // central differences with h = 1e-7 (1 + |x|).
  auto relative = [](double err, double scale) { return err / std::max(scale, 1e-300); };
  double first = 0.0, worst = 0.0, grad_err = 0.0, grad_max = 0.0;
  for (const double g : grad) grad_max = std::max(grad_max, std::abs(g));
  for (int v = 0; v < nv; v += std::max(1, nv / 97)) {
    const double h = 1e-7 * (1.0 + std::abs(x[v]));
    std::vector<double> xp = x, xm = x;
    xp[v] += h, xm[v] -= h;
    const double fd = (P.objective(xp.data()) - P.objective(xm.data())) / (2 * h);
    grad_err = std::max(grad_err, std::abs(fd - grad[v]));
    P.constraints(xp.data(), gp.data());
    P.constraints(xm.data(), gm.data());
    double err = 0.0, scale = 0.0;
    for (std::size_t e = 0; e < jac.size(); ++e) {
      if (P.jacobian_cols[e] != v) continue;
      const double d = (gp[P.jacobian_rows[e]] - gm[P.jacobian_rows[e]]) / (2 * h);
      err = std::max(err, std::abs(d - jac[e]));
      scale = std::max(scale, std::abs(d));
    }
    first = std::max(first, relative(err, scale));
    const std::vector<double> lp = lagrangian_gradient(xp), lm = lagrangian_gradient(xm);
    std::vector<double> column(nv, 0.0);
    for (std::size_t e = 0; e < hess.size(); ++e) {
      if (P.hessian_cols[e] == v) column[P.hessian_rows[e]] += hess[e];
      if (P.hessian_rows[e] == v && P.hessian_cols[e] != v) column[P.hessian_cols[e]] += hess[e];
    }
    err = scale = 0.0;
    for (int i = 0; i < nv; ++i) {
      const double d = (lp[i] - lm[i]) / (2 * h);
      err = std::max(err, std::abs(d - column[i]));
      scale = std::max(scale, std::abs(d));
    }
    worst = std::max(worst, relative(err, scale));
  }
  out.first_order = std::max({out.first_order, first, relative(grad_err, grad_max)});
  (away == 0.0 ? out.hessian_at_start : out.hessian_away) = worst;
  }
  return out;
}

}  // namespace uavsec
