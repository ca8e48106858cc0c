#include "planners/solvers/csdp_sdp.hpp"

#include <cmath>
#include <cstdlib>
#include <new>
#include <mutex>
#include <stdexcept>
#include <string>

// CSDP is C; its header has its own extern "C" guard. Nothing of it leaks
// out of this file.
#include <csdp/declarations.h>

#include "planners/solvers/solver_lock.hpp"

namespace uavsec {

namespace {

// CSDP frees everything with free(), so every array it will own comes from
// malloc. Allocation failure throws rather than handing CSDP a null.
template <typename T>
T* Malloc(std::size_t count) {
  void* p = std::malloc(sizeof(T) * (count == 0 ? 1 : count));
  if (p == nullptr) throw std::bad_alloc();
  return static_cast<T*>(p);
}

// A linked list of CSDP sparse blocks, each with its three malloc'd arrays.
void FreeSparseBlocks(sparseblock* p) {
  while (p != nullptr) {
    sparseblock* next = p->next;
    std::free(p->entries);
    std::free(p->iindices);
    std::free(p->jindices);
    std::free(p);
    p = next;
  }
}

// A malformed problem is the caller's bug, not the user's input: a
// std::logic_error (exit 1), never std::invalid_argument (exit 2).
[[noreturn]] void Malformed(const std::string& what) { throw std::logic_error("SolveSdp: " + what); }

std::string Where(int block, int constraint) {
  return constraint < 0 ? "C block " + std::to_string(block)
                        : "constraint " + std::to_string(constraint) + " block " + std::to_string(block);
}

// Checks that `m` has the shape of block `j`; `need_symmetric` for C (CSDP
// exits the process on an asymmetric C; constraints are read upper-only).
void CheckBlock(const SdpBlockShape& shape, const Eigen::MatrixXd& m, int j, int constraint, bool need_symmetric) {
  if (constraint >= 0 && m.size() == 0) return;  // an empty constraint block stands for zero
  const bool matrix = shape.type == SdpBlockType::kMatrix;
  const Eigen::Index rows = shape.size, cols = matrix ? shape.size : 1;
  if (m.rows() != rows || m.cols() != cols) {
    Malformed(Where(j, constraint) + " is " + std::to_string(m.rows()) + "x" + std::to_string(m.cols()) +
              ", the block is " + std::to_string(rows) + "x" + std::to_string(cols));
  }
  if (!m.allFinite()) Malformed(Where(j, constraint) + " has a non-finite entry");
  if (matrix && need_symmetric && m != m.transpose()) Malformed(Where(j, constraint) + " is not symmetric");
}

// Owns every CSDP structure of one solve. free_prob frees C, a, constraints,
// X, y, Z; the remaining work arrays are freed here, in the same way CSDP's
// own easy_sdp() frees them.
class CsdpWorkspace {
 public:
  CsdpWorkspace() = default;
  CsdpWorkspace(const CsdpWorkspace&) = delete;
  CsdpWorkspace& operator=(const CsdpWorkspace&) = delete;
  ~CsdpWorkspace() { Release(); }

  int n{0};  // order of X (sum of block sizes)
  int k{0};  // number of constraints
  blockmatrix C{0, nullptr};
  double* a{nullptr};
  constraintmatrix* constraints{nullptr};
  blockmatrix X{0, nullptr};
  double* y{nullptr};
  blockmatrix Z{0, nullptr};
  bool have_solution{false};

  // sdp()'s working storage (easy_sdp's list).
  bool have_work{false};
  blockmatrix work1{}, work2{}, work3{}, bestx{}, bestz{}, cholxinv{}, cholzinv{}, Zi{}, dZ{}, dX{};
  double* workvec[8]{};
  double *diagO{nullptr}, *besty{nullptr}, *rhs{nullptr}, *dy{nullptr}, *dy1{nullptr}, *Fp{nullptr}, *O{nullptr};
  sparseblock** byblocks{nullptr};
  constraintmatrix fill{nullptr};

 private:
  void Release() {
    if (have_work) {
      free_mat(work1);
      free_mat(work2);
      free_mat(work3);
      free_mat_packed(bestx);
      free_mat_packed(bestz);
      free_mat_packed(cholxinv);
      free_mat_packed(cholzinv);
      free_mat(Zi);
      free_mat(dZ);
      free_mat(dX);
    }
    for (double* v : workvec) std::free(v);
    for (double* v : {diagO, besty, rhs, dy, dy1, Fp, O}) std::free(v);
    std::free(byblocks);
    FreeSparseBlocks(fill.blocks);
    if (have_solution) {
      free_prob(n, k, C, a, constraints, X, y, Z);
      return;
    }
    // Before initsoln, X, y and Z do not exist: free the problem by hand
    // (free_prob would free the unallocated X and Z blocks).
    std::free(a);
    if (C.blocks != nullptr) {
      for (int j = 1; j <= C.nblocks; ++j) std::free(C.blocks[j].data.vec);  // vec and mat share storage
      std::free(C.blocks);
    }
    if (constraints != nullptr) {
      for (int i = 1; i <= k; ++i) {
        FreeSparseBlocks(constraints[i].blocks);
      }
      std::free(constraints);
    }
  }
};

// Builds C (dense, Fortran order, 1-indexed) from the Eigen blocks.
void BuildObjective(const SdpProblem& problem, CsdpWorkspace& ws) {
  const int p = static_cast<int>(problem.shapes.size());
  ws.C.nblocks = p;
  ws.C.blocks = Malloc<blockrec>(p + 1);
  for (int j = 1; j <= p; ++j) ws.C.blocks[j].data.vec = nullptr;
  for (int j = 1; j <= p; ++j) {
    const SdpBlockShape& shape = problem.shapes[j - 1];
    const Eigen::MatrixXd& m = problem.c[j - 1];
    blockrec& b = ws.C.blocks[j];
    b.blocksize = shape.size;
    if (shape.type == SdpBlockType::kMatrix) {
      b.blockcategory = MATRIX;
      b.data.mat = Malloc<double>(static_cast<std::size_t>(shape.size) * shape.size);
      for (int c = 1; c <= shape.size; ++c) {
        for (int r = 1; r <= shape.size; ++r) b.data.mat[ijtok(r, c, shape.size)] = m(r - 1, c - 1);
      }
    } else {
      b.blockcategory = DIAG;
      b.data.vec = Malloc<double>(shape.size + 1);
      for (int r = 1; r <= shape.size; ++r) b.data.vec[r] = m(r - 1, 0);
    }
  }
}

// Builds constraint i's linked list of sparse blocks (upper triangle only,
// exact zeros dropped). The list is built in block order; CSDP requires
// nothing more of its order.
void BuildConstraint(const SdpProblem& problem, int i, CsdpWorkspace& ws) {
  const SdpConstraint& con = problem.constraints[i - 1];
  sparseblock** tail = &ws.constraints[i].blocks;
  for (int j = 1; j <= static_cast<int>(problem.shapes.size()); ++j) {
    const SdpBlockShape& shape = problem.shapes[j - 1];
    const Eigen::MatrixXd& m = con.a[j - 1];
    if (m.size() == 0) continue;  // zero block
    const bool matrix = shape.type == SdpBlockType::kMatrix;
    int count = 0;
    for (int c = 0; c < m.cols(); ++c) {
      for (int r = 0; r < (matrix ? c + 1 : m.rows()); ++r) count += m(r, c) != 0.0;
    }
    if (count == 0) continue;
    sparseblock* blk = Malloc<sparseblock>(1);
    blk->next = nullptr;
    blk->nextbyblock = nullptr;
    blk->entries = nullptr;
    blk->iindices = nullptr;
    blk->jindices = nullptr;
    *tail = blk;  // owned by the list from here on
    tail = &blk->next;
    blk->entries = Malloc<double>(count + 1);
    blk->iindices = Malloc<int>(count + 1);
    blk->jindices = Malloc<int>(count + 1);
    blk->numentries = count;
    blk->blocknum = j;
    blk->blocksize = shape.size;
    blk->constraintnum = i;
    int e = 0;
    for (int c = 0; c < m.cols(); ++c) {
      for (int r = 0; r < (matrix ? c + 1 : m.rows()); ++r) {
        if (m(r, c) == 0.0) continue;
        ++e;
        blk->entries[e] = m(r, c);
        blk->iindices[e] = r + 1;
        blk->jindices[e] = matrix ? c + 1 : r + 1;
      }
    }
    // easy_sdp's hand-tuned density rule; diagonal blocks are always sparse.
    const double kk = ws.k, ne = count, bs = shape.size;
    blk->issparse = (!matrix || !((kk * kk * ne * ne > 0.125 * kk * bs * bs * bs) && count > 5)) ? 1 : 0;
  }
}

// The cross links and fill structure sdp() expects, as easy_sdp builds them.
void PrepareWork(CsdpWorkspace& ws) {
  const int n = ws.n, k = ws.k;
  alloc_mat(ws.C, &ws.work1);
  alloc_mat(ws.C, &ws.work2);
  alloc_mat(ws.C, &ws.work3);
  alloc_mat_packed(ws.C, &ws.bestx);
  alloc_mat_packed(ws.C, &ws.bestz);
  alloc_mat_packed(ws.C, &ws.cholxinv);
  alloc_mat_packed(ws.C, &ws.cholzinv);
  alloc_mat(ws.C, &ws.Zi);
  alloc_mat(ws.C, &ws.dZ);
  alloc_mat(ws.C, &ws.dX);
  ws.have_work = true;
  const int nk = (n > k ? n : k) + 1;
  for (double*& v : ws.workvec) v = Malloc<double>(nk);
  ws.diagO = Malloc<double>(nk);
  ws.besty = Malloc<double>(k + 1);
  ws.rhs = Malloc<double>(k + 1);
  ws.dy = Malloc<double>(k + 1);
  ws.dy1 = Malloc<double>(k + 1);
  ws.Fp = Malloc<double>(k + 1);
  const int ldam = (k % 2 == 0) ? k + 1 : k;  // CSDP's own choice (cache)
  ws.O = Malloc<double>(static_cast<std::size_t>(ldam) * ldam);

  // nextbyblock: each constraint's block points to the next constraint's
  // block of the same number.
  for (int i = 1; i <= k; ++i) {
    for (sparseblock* p = ws.constraints[i].blocks; p != nullptr; p = p->next) {
      for (int i2 = i + 1; i2 <= k && p->nextbyblock == nullptr; ++i2) {
        for (sparseblock* q = ws.constraints[i2].blocks; q != nullptr; q = q->next) {
          if (q->blocknum == p->blocknum) {
            p->nextbyblock = q;
            break;
          }
        }
      }
    }
  }
  ws.byblocks = Malloc<sparseblock*>(ws.C.nblocks + 1);
  for (int j = 0; j <= ws.C.nblocks; ++j) ws.byblocks[j] = nullptr;
  for (int i = 1; i <= k; ++i) {
    for (sparseblock* p = ws.constraints[i].blocks; p != nullptr; p = p->next) {
      if (ws.byblocks[p->blocknum] == nullptr) ws.byblocks[p->blocknum] = p;
    }
  }
  makefill(k, ws.C, ws.constraints, &ws.fill, ws.work1, /*printlevel=*/0);
  sort_entries(k, ws.C, ws.constraints);
}

SdpStatus StatusOf(int code) {
  switch (code) {
    case 0: return SdpStatus::kOptimal;
    case 1: return SdpStatus::kPrimalInfeasible;
    case 2: return SdpStatus::kDualInfeasible;
    case 3: return SdpStatus::kPartial;
    default: return SdpStatus::kFailed;
  }
}

}  // namespace

std::string ToString(SdpStatus status) {
  switch (status) {
    case SdpStatus::kOptimal: return "optimal";
    case SdpStatus::kPrimalInfeasible: return "primal_infeasible";
    case SdpStatus::kDualInfeasible: return "dual_infeasible";
    case SdpStatus::kPartial: return "partial";
    case SdpStatus::kFailed: return "failed";
  }
  return "unknown";
}

SdpBlocks SdpProblem::ZeroBlocks() const {
  SdpBlocks blocks;
  blocks.reserve(shapes.size());
  for (const SdpBlockShape& s : shapes) {
    blocks.push_back(s.type == SdpBlockType::kMatrix ? Eigen::MatrixXd::Zero(s.size, s.size)
                                                     : Eigen::MatrixXd::Zero(s.size, 1));
  }
  return blocks;
}

void SdpOptions::Validate() const { ValidateByCheck("SdpOptions", *this); }

void SdpOptions::Check(const FieldChecker& c) const {
  c.Positive("axtol", axtol);
  c.Positive("atytol", atytol);
  c.Positive("objtol", objtol);
  c.Positive("pinftol", pinftol);
  c.Positive("dinftol", dinftol);
  c.AtLeast("max_iterations", max_iterations, 1);
}

SdpSolution SolveSdp(const SdpProblem& problem, const SdpOptions& options) {
  options.Validate();
  // CSDP 6.2 is a C library written for one solve at a time (its sources
  // keep timing statistics in globals); serialize the calls of a process.
  const std::lock_guard<std::mutex> lock(SolverMutex(SolverLibrary::kCsdp));
  const int p = static_cast<int>(problem.shapes.size());
  const int k = static_cast<int>(problem.constraints.size());
  if (p == 0) Malformed("no blocks");
  if (k == 0) Malformed("no constraints (CSDP needs at least one)");
  if (static_cast<int>(problem.c.size()) != p) {
    Malformed("C has " + std::to_string(problem.c.size()) + " blocks, the problem " + std::to_string(p));
  }
  int n = 0;
  for (int j = 0; j < p; ++j) {
    if (problem.shapes[j].size < 1) Malformed("block " + std::to_string(j + 1) + " has size < 1");
    n += problem.shapes[j].size;
    CheckBlock(problem.shapes[j], problem.c[j], j + 1, -1, true);
  }
  for (int i = 0; i < k; ++i) {
    const SdpConstraint& con = problem.constraints[i];
    if (static_cast<int>(con.a.size()) != p) {
      Malformed("constraint " + std::to_string(i + 1) + " has " + std::to_string(con.a.size()) + " blocks");
    }
    if (!std::isfinite(con.b)) Malformed("constraint " + std::to_string(i + 1) + " has a non-finite b");
    bool any = false;
    for (int j = 0; j < p; ++j) {
      CheckBlock(problem.shapes[j], con.a[j], j + 1, i + 1, false);
      const Eigen::MatrixXd& m = con.a[j];
      if (m.size() == 0) continue;
      any = any || (problem.shapes[j].type == SdpBlockType::kMatrix
                        ? m.triangularView<Eigen::Upper>().toDenseMatrix().any()
                        : m.any());
    }
    if (!any) Malformed("constraint " + std::to_string(i + 1) + " has no nonzero entry");
  }

  CsdpWorkspace ws;
  ws.n = n;
  ws.k = k;
  BuildObjective(problem, ws);
  ws.a = Malloc<double>(k + 1);
  for (int i = 1; i <= k; ++i) ws.a[i] = problem.constraints[i - 1].b;
  ws.constraints = Malloc<constraintmatrix>(k + 1);
  for (int i = 0; i <= k; ++i) ws.constraints[i].blocks = nullptr;
  for (int i = 1; i <= k; ++i) BuildConstraint(problem, i, ws);

  initsoln(n, k, ws.C, ws.a, ws.constraints, &ws.X, &ws.y, &ws.Z);
  ws.have_solution = true;
  PrepareWork(ws);

  // CSDP's defaults (initparams) apart from the tolerances, set here so that
  // no param.csdp is read and nothing is printed.
  paramstruc params{};
  params.axtol = options.axtol;
  params.atytol = options.atytol;
  params.objtol = options.objtol;
  params.pinftol = options.pinftol;
  params.dinftol = options.dinftol;
  params.maxiter = options.max_iterations;
  params.minstepfrac = 0.90;
  params.maxstepfrac = 0.97;
  params.minstepp = 1.0e-8;
  params.minstepd = 1.0e-8;
  params.usexzgap = 1;
  params.tweakgap = 0;
  params.affine = 0;
  params.perturbobj = 1;
  params.fastmode = 0;

  SdpSolution sol;
  const int code = sdp(n, k, ws.C, ws.a, /*constant_offset=*/0.0, ws.constraints, ws.byblocks, ws.fill, ws.X,
                       ws.y, ws.Z, ws.cholxinv, ws.cholzinv, &sol.primal_objective, &sol.dual_objective,
                       ws.work1, ws.work2, ws.work3, ws.workvec[0], ws.workvec[1], ws.workvec[2], ws.workvec[3],
                       ws.workvec[4], ws.workvec[5], ws.workvec[6], ws.workvec[7], ws.diagO, ws.bestx,
                       ws.besty, ws.bestz, ws.Zi, ws.O, ws.rhs, ws.dZ, ws.dX, ws.dy, ws.dy1, ws.Fp,
                       /*printlevel=*/0, params);
  if (code < 0 || code > 10) {
    throw std::runtime_error("SolveSdp: sdp() returned the undocumented code " + std::to_string(code));
  }
  sol.csdp_code = code;
  sol.status = StatusOf(code);
  sol.x.reserve(p);
  for (int j = 1; j <= p; ++j) {
    const blockrec& b = ws.X.blocks[j];
    if (b.blockcategory == MATRIX) {
      Eigen::MatrixXd m(b.blocksize, b.blocksize);
      for (int c = 1; c <= b.blocksize; ++c) {
        for (int r = 1; r <= b.blocksize; ++r) m(r - 1, c - 1) = b.data.mat[ijtok(r, c, b.blocksize)];
      }
      sol.x.push_back(0.5 * (m + m.transpose()));
    } else {
      Eigen::MatrixXd v(b.blocksize, 1);
      for (int r = 1; r <= b.blocksize; ++r) v(r - 1, 0) = b.data.vec[r];
      sol.x.push_back(std::move(v));
    }
  }
  sol.y.resize(k);
  for (int i = 1; i <= k; ++i) sol.y[i - 1] = ws.y[i];
  return sol;
}

}  // namespace uavsec
