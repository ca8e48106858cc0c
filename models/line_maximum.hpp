#pragma once
/// @file
/// A maximum of a function of one variable along a ray t >= 0 from a point
/// whose value is known, from values alone (issue 15: the city's
/// worst-case search along the disk's boundary).
///
/// Doubling steps climb while the value rises; the first step that does
/// not rise closes a bracket, in which Brent's method (R. P. Brent,
/// "Algorithms for Minimization without Derivatives", 1973, ch. 5: a
/// parabola through the best three points where it falls well inside the
/// bracket, a golden-section step where not) narrows it to the tolerance.
/// One value per step, where a Newton step needs three (the point and its
/// central differences): on a smooth peak the parabolas converge
/// superlinearly, and on a step (a wall's shadow along the circle, where
/// no derivative says anything) the golden sections still shrink the
/// bracket by 0.618 per value.
///
/// The result is a local maximum to within 2 tolerances (the termination
/// test of Brent's method), never below the start: t = 0 and the start's
/// value when no value tried was higher. The tolerance is absolute, in t's
/// units, and should stay well above sqrt(machine epsilon) times the scale
/// of t over which f changes: below that, rounding of f blurs where its
/// maximum is (the city's 1e-6 m on arcs of at most pi * 50 m is far above).

#include <functional>
#include <limits>

namespace uavsec {

class FieldChecker;

/// All lengths in t's units.
struct LineMaximumOptions {
  double first_step{1.0};                                    ///< the first trial's t; > 0
  double max_step{std::numeric_limits<double>::infinity()};  ///< no t beyond it; >= first_step
  double tolerance{1e-6};  ///< the final bracket is at most 4 tolerances wide; > 0
  int max_evaluations{200};  ///< a bound on the values asked for; >= 1
  /// The rules, for Validate() (models/validation.hpp).
  void Check(const FieldChecker& c) const;
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

struct LineMaximum {
  double t{0.0};      ///< the best t found (0: the start)
  double value{0.0};  ///< f(t) (the start's value for t = 0)
  int evaluations{0};  ///< the calls of f
};

/// The maximum of f along t >= 0 from f(0) = f0 (f is not called at 0).
/// f may return -inf or nan for a point it cannot score: neither is ever
/// higher than a value, so such a point ends a climb. f0 may be -inf (any
/// value is higher) but not nan, which nothing is higher than: throws
/// std::invalid_argument, as for invalid options.
LineMaximum MaximizeAlongRay(const std::function<double(double)>& f, double f0, const LineMaximumOptions& options);

}  // namespace uavsec
