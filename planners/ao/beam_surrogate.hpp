#pragma once
/// @file
/// An exact solver for the beam block's per-slot SCA surrogate (beam_block.hpp),
/// instead of a generic CSDP call: with the span reduction the surrogate has a
/// real r x r matrix variable, r <= 2, so three unknowns, and CSDP's per-call
/// setup costs far more than the problem (issue 15).
///
///     maximize  F(Y) = tr(C Y) - sum_{t=1,2} k_t / (c_t + tr(A_t Y))
///     over      Y >= 0 (real symmetric r x r),  tr Y <= 1,
///
/// with A_t >= 0, c_t > 0, k_t > 0: F is concave (each -k / (affine > 0) is).
/// It is the same problem the CSDP path poses with the 2 x 2 LMIs
/// [[v, 1], [1, u / u0]] >= 0 (v >= u0 / u, objective -v / ln 2).
///
/// Method: a primal log-barrier, maximize F + tau (log det Y + log(1 - tr Y))
/// by damped Newton steps in the r (r + 1) / 2 unknowns, following the path
/// from tau = 10 x F's largest slope at the start down to 1e-12 |F| by
/// factors of 10 (starting below F's scale leaves Newton a first phase of
/// thousands of short steps). The barrier's optimum is within nu tau of F's
/// (nu = r + 1, the barrier parameter), so the returned value is within
/// 3e-12 |F| of the optimum, tighter than CSDP's tolerances of 1e-8
/// (measured on 2 000 random instances: the two agree to 6.2e-9 relative;
/// tests/planners/ao/beam_surrogate_test.cpp).
/// When the optimum is not unique (a zero power price lets tr Y move along
/// a face) both return some point of the optimal face, not the same one.

#include <array>

#include <Eigen/Core>

namespace uavsec {

struct BeamSurrogate {
  int dim{2};  ///< r: 1 or 2 (the upper-left r x r parts of the matrices are used)
  Eigen::Matrix2d c{Eigen::Matrix2d::Zero()};                              ///< C, symmetric
  std::array<Eigen::Matrix2d, 2> a{Eigen::Matrix2d::Zero(), Eigen::Matrix2d::Zero()};  ///< A_t, symmetric PSD
  std::array<double, 2> offset{1.0, 1.0};  ///< c_t > 0
  std::array<double, 2> weight{0.0, 0.0};  ///< k_t >= 0
};

struct BeamSurrogateSolution {
  Eigen::MatrixXd y;        ///< the r x r optimum
  double objective{0.0};    ///< F(y)
  int newton_steps{0};
  bool converged{false};    ///< every barrier stage ended on Newton's stopping rule
};

/// @throws std::logic_error (the caller's bug) if dim is not 1 or 2, an
///   offset is not > 0, a weight is negative, or a matrix is not finite.
BeamSurrogateSolution SolveBeamSurrogate(const BeamSurrogate& problem);

/// F(Y) of the problem (no barrier).
double BeamSurrogateObjective(const BeamSurrogate& problem, const Eigen::MatrixXd& y);

}  // namespace uavsec
