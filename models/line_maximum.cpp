#include "models/line_maximum.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "models/validation.hpp"

namespace uavsec {

void LineMaximumOptions::Check(const FieldChecker& c) const {
  c.Positive("first_step", first_step);
  // max_step may be infinite: no bound.
  c.Require(max_step >= first_step, "max_step", FieldChecker::Format(max_step), "must be >= first_step");
  c.Positive("tolerance", tolerance);
  c.AtLeast("max_evaluations", max_evaluations, 1);
}

void LineMaximumOptions::Validate() const { ValidateByCheck("LineMaximumOptions", *this); }

LineMaximum MaximizeAlongRay(const std::function<double(double)>& f, double f0, const LineMaximumOptions& options) {
  options.Validate();
  if (std::isnan(f0)) throw std::invalid_argument("MaximizeAlongRay: the start's value f0 is nan");
  LineMaximum best{0.0, f0, 0};
  auto value = [&](double t) {
    ++best.evaluations;
    return f(t);
  };
  // Climb: the distance doubles with each step that rises; a step that
  // does not rise closes the bracket [lo, hi] around the best t.
  double lo = 0.0, t = options.first_step, hi = t;
  for (;;) {
    if (best.evaluations == options.max_evaluations) return best;
    const double v = value(t);
    if (!(v > best.value)) {
      hi = t;
      break;
    }
    lo = best.t;
    best.t = t;
    best.value = v;
    if (t >= options.max_step) return best;  // still rising at the bound
    t = std::min(options.max_step, t + 2.0 * (t - lo));
  }
  // Brent's minimization of -f on [lo, hi] from x = best.t (his notation:
  // x the best point, w the second best, v the previous w; e the step
  // before last, d the last). A point is taken only if strictly higher,
  // so that the result is never below the start.
  constexpr double kGolden = 0.3819660112501051;  // (3 - sqrt 5) / 2
  const double tol1 = options.tolerance, tol2 = 2.0 * tol1;
  double a = lo, b = hi;
  double x = best.t, w = x, v = x;
  double fx = -best.value, fw = fx, fv = fx;
  double d = 0.0, e = 0.0;
  while (best.evaluations < options.max_evaluations) {
    const double xm = 0.5 * (a + b);
    if (std::abs(x - xm) <= tol2 - 0.5 * (b - a)) break;
    bool golden = true;
    if (std::abs(e) > tol1) {
      // The parabola through (x, fx), (w, fw), (v, fv): its vertex at x + p / q.
      const double r = (x - w) * (fx - fv);
      double q = (x - v) * (fx - fw);
      double p = (x - v) * q - (x - w) * r;
      q = 2.0 * (q - r);
      if (q > 0.0) p = -p;
      q = std::abs(q);
      const double e_before = e;
      e = d;
      // Taken if it lies inside the bracket and moves less than half the
      // step before last (else the parabolas may creep).
      if (std::abs(p) < std::abs(0.5 * q * e_before) && p > q * (a - x) && p < q * (b - x)) {
        d = p / q;
        const double u = x + d;
        if (u - a < tol2 || b - u < tol2) d = xm >= x ? tol1 : -tol1;
        golden = false;
      }
    }
    if (golden) {
      e = x >= xm ? a - x : b - x;
      d = kGolden * e;
    }
    // Never closer than the tolerance to x: a smaller step tells nothing.
    const double u = std::abs(d) >= tol1 ? x + d : x + (d >= 0.0 ? tol1 : -tol1);
    const double fu = -value(u);
    if (fu < fx) {
      (u >= x ? a : b) = x;
      v = w;
      fv = fw;
      w = x;
      fw = fx;
      x = u;
      fx = fu;
    } else {
      (u < x ? a : b) = u;
      if (fu <= fw || w == x) {
        v = w;
        fv = fw;
        w = u;
        fw = fu;
      } else if (fu <= fv || v == x || v == w) {
        v = u;
        fv = fu;
      }
    }
  }
  best.t = x;
  best.value = -fx;
  return best;
}

}  // namespace uavsec
