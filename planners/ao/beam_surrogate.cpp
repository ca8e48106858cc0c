#include "planners/ao/beam_surrogate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace uavsec {
namespace {

// The unknowns z: (y11) for r = 1, (y11, y12, y22) for r = 2. A linear map
// tr(M Y) is coeff(M) . z (the off-diagonal entry counts twice).
Eigen::Vector3d Coeff(const Eigen::Matrix2d& m, int r) {
  return r == 1 ? Eigen::Vector3d(m(0, 0), 0.0, 0.0) : Eigen::Vector3d(m(0, 0), m(0, 1) + m(1, 0), m(1, 1));
}

Eigen::Matrix2d ToMatrix(const Eigen::Vector3d& z, int r) {
  Eigen::Matrix2d y;
  y << z(0), (r == 2 ? z(1) : 0.0), (r == 2 ? z(1) : 0.0), (r == 2 ? z(2) : 0.0);
  return y;
}

struct Linear {
  Eigen::Vector3d c, a0, a1, trace;
};

double Value(const BeamSurrogate& p, const Linear& l, const Eigen::Vector3d& z) {
  return l.c.dot(z) - p.weight[0] / (p.offset[0] + l.a0.dot(z)) - p.weight[1] / (p.offset[1] + l.a1.dot(z));
}

// log det Y (-inf outside the cone), for the barrier.
double LogDet(const Eigen::Vector3d& z, int r) {
  constexpr double kMinusInf = -std::numeric_limits<double>::infinity();
  if (r == 1) return z(0) > 0.0 ? std::log(z(0)) : kMinusInf;
  const double d = z(0) * z(2) - z(1) * z(1);
  return (z(0) > 0.0 && d > 0.0) ? std::log(d) : kMinusInf;
}

}  // namespace

double BeamSurrogateObjective(const BeamSurrogate& p, const Eigen::MatrixXd& y) {
  double f = 0.0;
  const int r = p.dim;
  for (int i = 0; i < r; ++i) {
    for (int j = 0; j < r; ++j) f += p.c(i, j) * y(i, j);
  }
  for (int t = 0; t < 2; ++t) {
    double s = p.offset[t];
    for (int i = 0; i < r; ++i) {
      for (int j = 0; j < r; ++j) s += p.a[t](i, j) * y(i, j);
    }
    f -= p.weight[t] / s;
  }
  return f;
}

BeamSurrogateSolution SolveBeamSurrogate(const BeamSurrogate& p) {
  const int r = p.dim;
  if (r != 1 && r != 2) throw std::logic_error("SolveBeamSurrogate: dim must be 1 or 2");
  for (int t = 0; t < 2; ++t) {
    if (!(p.offset[t] > 0.0) || !(p.weight[t] >= 0.0) || !p.a[t].allFinite() || !std::isfinite(p.weight[t])) {
      throw std::logic_error("SolveBeamSurrogate: term " + std::to_string(t) + " needs offset > 0, weight >= 0, finite A");
    }
  }
  if (!p.c.allFinite()) throw std::logic_error("SolveBeamSurrogate: C is not finite");
  const Linear l{Coeff(p.c, r), Coeff(p.a[0], r), Coeff(p.a[1], r), Coeff(Eigen::Matrix2d::Identity(), r)};
  const int m = r == 1 ? 1 : 3;
  // Start at the center: Y = I / (2 r), tr Y = 1/2.
  Eigen::Vector3d z = r == 1 ? Eigen::Vector3d(0.5, 0.0, 0.0) : Eigen::Vector3d(0.25, 0.0, 0.25);
  BeamSurrogateSolution out;
  out.converged = true;
  auto barrier = [&](const Eigen::Vector3d& x, double tau) {
    const double t = l.trace.dot(x);
    const double ld = LogDet(x, r);
    if (!(t < 1.0) || !std::isfinite(ld)) return -std::numeric_limits<double>::infinity();
    return Value(p, l, x) + tau * (ld + std::log(1.0 - t));
  };
  // Path following from a barrier weight on the scale of F's slope at the
  // start (jamming-to-noise ratios make it 1e5 and more): a first weight far
  // below it leaves damped Newton a long first phase, a number of steps of
  // the order of F's range over the weight.
  Eigen::Vector3d slope = l.c;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector3d& a = k == 0 ? l.a0 : l.a1;
    const double s0 = p.offset[k] + a.dot(z);
    slope += p.weight[k] / (s0 * s0) * a;
  }
  const double tau0 = 10.0 * std::max(1.0, slope.head(m).cwiseAbs().maxCoeff());
  const double tau_end = 1e-12 * std::max(1.0, std::abs(Value(p, l, z)));
  for (double tau = tau0; tau >= 0.5 * tau_end; tau *= 0.1) {
    bool stage_converged = false;
    for (int it = 0; it < 100; ++it) {
      const double t = l.trace.dot(z);
      Eigen::Vector3d g = l.c;
      Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
      for (int k = 0; k < 2; ++k) {
        const Eigen::Vector3d& a = k == 0 ? l.a0 : l.a1;
        const double s = p.offset[k] + a.dot(z);
        g += p.weight[k] / (s * s) * a;
        h -= 2.0 * p.weight[k] / (s * s * s) * (a * a.transpose());
      }
      // log det: D = y11 y22 - y12^2 (r = 2), D = y11 (r = 1).
      Eigen::Vector3d gd;
      Eigen::Matrix3d hd;
      double d;
      if (r == 1) {
        d = z(0);
        gd << 1.0, 0.0, 0.0;
        hd.setZero();
      } else {
        d = z(0) * z(2) - z(1) * z(1);
        gd << z(2), -2.0 * z(1), z(0);
        hd << 0.0, 0.0, 1.0, 0.0, -2.0, 0.0, 1.0, 0.0, 0.0;
      }
      g += tau * (gd / d - l.trace / (1.0 - t));
      h += tau * (hd / d - gd * gd.transpose() / (d * d) - l.trace * l.trace.transpose() / ((1.0 - t) * (1.0 - t)));
      // Newton's ascent step on the m unknowns. h is negative definite there
      // (F is concave and log det, log(1 - tr) strictly so), hence a
      // fixed-size Cholesky of -h rather than a pivoting LDL^T of a dynamic
      // block: ~1/5 of the beam block's time. A failed factorization (h not
      // negative definite to round-off) ends the stage unconverged, as a
      // non-finite step does.
      Eigen::Vector3d step = Eigen::Vector3d::Zero();
      if (m == 1) {
        step(0) = -g(0) / h(0, 0);
      } else {
        const Eigen::LLT<Eigen::Matrix3d> llt(-h);
        if (llt.info() != Eigen::Success) break;
        step = llt.solve(g);
      }
      const double decrement = g.head(m).dot(step.head(m));  // >= 0
      if (!(decrement >= 0.0) || !step.allFinite()) break;
      const double b0 = barrier(z, tau);
      if (decrement <= 1e-13 * std::max(1.0, std::abs(b0))) {
        stage_converged = true;
        break;
      }
      // Backtracking (Armijo) that keeps Y inside the cone and tr Y < 1, and
      // keeps a step from jumping almost onto the boundary (y11, det Y and
      // 1 - tr Y shrink at most tenfold per step): from there Newton on the
      // log barrier only doubles the distance per step, so it would crawl
      // back for dozens of steps.
      const double det = r == 1 ? z(0) : z(0) * z(2) - z(1) * z(1);
      auto not_too_close = [&](const Eigen::Vector3d& x) {
        const double det_x = r == 1 ? x(0) : x(0) * x(2) - x(1) * x(1);
        return x(0) >= 0.1 * z(0) && det_x >= 0.1 * det && 1.0 - l.trace.dot(x) >= 0.1 * (1.0 - t);
      };
      double alpha = 1.0;
      Eigen::Vector3d next = z;
      bool moved = false;
      for (int ls = 0; ls < 60; ++ls, alpha *= 0.5) {
        next = z + alpha * step;
        if (not_too_close(next) && barrier(next, tau) >= b0 + 0.25 * alpha * decrement) {
          moved = true;
          break;
        }
      }
      ++out.newton_steps;
      if (!moved) {  // no ascent left at double precision: this stage is done
        stage_converged = true;
        break;
      }
      z = next;
    }
    out.converged = out.converged && stage_converged;
  }
  out.y = ToMatrix(z, r).topLeftCorner(r, r);
  out.objective = BeamSurrogateObjective(p, out.y);
  return out;
}

}  // namespace uavsec
