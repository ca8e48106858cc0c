#pragma once
/// @file
/// The one adapter around CSDP (Borchers' primal-dual interior-point SDP
/// solver, Debian's libsdp-dev). CSDP's headers declare untyped BLAS
/// prototypes and the library exports plain names (`trans`, `norm2`, `sdp`,
/// ...), so they are included by csdp_sdp.cpp only; this header speaks Eigen.
///
/// Problem, in CSDP's primal form:
///
///     maximize    tr(C X)
///     subject to  tr(A_i X) = b_i,   i = 1..m
///                 X = diag(X_1, ..., X_p) >= 0   (positive semidefinite)
///
/// where every block X_j is either a symmetric matrix block (X_j >= 0) or a
/// diagonal block (a vector of LP variables x >= 0). An inequality
/// tr(A X) <= b becomes an equality with one more diagonal slack variable.
///
/// The adapter never prints (it calls `sdp()` itself with its own parameters
/// and printlevel 0, so no `param.csdp` in the working directory is read) and
/// owns every malloc'd CSDP array (freed with `free_prob` and the fill list,
/// also when an exception is thrown).
///
/// Thread safety: SolveSdp may be called from several threads; the solves
/// are serialized by a process-wide mutex, because CSDP was written for one
/// solve at a time and its thread safety is not documented (this build
/// exports no data symbols, but that is not a guarantee we can test).

#include <string>
#include <vector>

#include <Eigen/Core>

#include "models/validation.hpp"

namespace uavsec {

/// Kind of one block of X.
enum class SdpBlockType {
  kMatrix,    ///< symmetric size x size block, constrained PSD
  kDiagonal,  ///< size LP variables, each >= 0
};

struct SdpBlockShape {
  SdpBlockType type{SdpBlockType::kMatrix};
  int size{1};  ///< >= 1
};

/// A block-diagonal symmetric matrix in the problem's block structure:
/// entry j is size x size for a matrix block (only the upper triangle is read
/// for constraint matrices; C must be symmetric) and size x 1 (the diagonal)
/// for a diagonal block.
using SdpBlocks = std::vector<Eigen::MatrixXd>;

/// tr(A X) = b. Blocks of A that are entirely zero are simply not passed to
/// CSDP; an empty (0 x 0) block of A also stands for a zero block, so a
/// constraint need only fill the blocks it touches. A constraint whose blocks are all zero is
/// rejected (CSDP would exit the process).
struct SdpConstraint {
  SdpBlocks a;
  double b{0.0};
};

struct SdpProblem {
  std::vector<SdpBlockShape> shapes;
  SdpBlocks c;                             ///< objective matrix C
  std::vector<SdpConstraint> constraints;  ///< at least one (CSDP's rule)

  /// Zero C and zero constraint matrices shaped like `shapes`.
  SdpBlocks ZeroBlocks() const;
  /// One empty (= zero) block per shape: a constraint's blocks to fill sparsely.
  SdpBlocks EmptyBlocks() const { return SdpBlocks(shapes.size()); }
};

/// What the caller acts on; codes as CSDP's `sdp()` returns them.
enum class SdpStatus {
  kOptimal = 0,           ///< solved to full accuracy
  kPrimalInfeasible = 1,  ///< no X satisfies the constraints (y, Z are a certificate)
  kDualInfeasible = 2,    ///< the objective is unbounded above (X is a certificate)
  kPartial = 3,           ///< solved, but not to full accuracy (within 1000x of the tolerances)
  kFailed = 4,            ///< codes 4..10: max iterations, stuck, lack of progress, singular, NaN, signal
};

/// "optimal", "primal_infeasible", "dual_infeasible", "partial", "failed".
std::string ToString(SdpStatus status);

/// CSDP's own parameters (its param.csdp keys, same defaults).
struct SdpOptions {
  double axtol{1e-8};    ///< relative primal infeasibility tolerance
  double atytol{1e-8};   ///< relative dual infeasibility tolerance
  double objtol{1e-8};   ///< relative duality gap tolerance
  double pinftol{1e8};   ///< primal infeasibility certificate threshold
  double dinftol{1e8};   ///< dual infeasibility certificate threshold
  int max_iterations{100};

  /// @throws std::invalid_argument naming every bad field (tolerances > 0,
  /// max_iterations >= 1).
  void Validate() const;
  /// Records every broken rule in `c` (for options structs that nest this one).
  void Check(const FieldChecker& c) const;
};

struct SdpSolution {
  SdpStatus status{SdpStatus::kFailed};
  int csdp_code{-1};             ///< CSDP's raw return code (0..10)
  SdpBlocks x;                   ///< primal X, full symmetric blocks (diagonal blocks as vectors)
  Eigen::VectorXd y;             ///< dual multipliers, y[i] for constraint i (0-based)
  double primal_objective{0.0};  ///< tr(C X)
  double dual_objective{0.0};    ///< b^T y
  /// True for kOptimal and kPartial: X is a usable (near-)optimal point.
  bool usable() const { return status == SdpStatus::kOptimal || status == SdpStatus::kPartial; }
};

/// Solves `problem` with CSDP from its default starting point (`initsoln`).
/// Run-time outcomes (infeasible, unbounded, not converged) come back in
/// SdpSolution::status.
/// @throws std::logic_error, not std::invalid_argument (message starts with "SolveSdp:"), for a
///   malformed problem: no blocks or constraints, a block size < 1, block
///   shapes that do not match, a non-symmetric or non-finite C or A, or a
///   constraint with no nonzero entry.
/// @throws std::runtime_error (naming the CSDP function) if CSDP returns a
///   code outside 0..10.
SdpSolution SolveSdp(const SdpProblem& problem, const SdpOptions& options = {});

}  // namespace uavsec
