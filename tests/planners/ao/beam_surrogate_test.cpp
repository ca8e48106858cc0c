#include "planners/ao/beam_surrogate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "models/plan.hpp"
#include "models/see_bound.hpp"
#include "planners/ao/beam_block.hpp"
#include "planners/direct_path.hpp"
#include "planners/registry.hpp"
#include "planners/solvers/csdp_sdp.hpp"
#include "tests/models/expect_bug.hpp"

namespace uavsec {
namespace {

constexpr double kLn2 = std::numbers::ln2;

// The problem as the CSDP path poses it (SlotBeamOptimizer::FillSurrogate):
// Y, the LMIs [[v, 1], [1, w]] with w = (c + tr(A Y)) / u0, u0 = k ln 2 (so
// that w ~ 1 near the current beam), objective tr(C Y) - (v1 + v2) / ln 2.
SdpProblem AsSdp(const BeamSurrogate& s) {
  const int r = s.dim;
  SdpProblem p;
  p.shapes = {{SdpBlockType::kMatrix, r}, {SdpBlockType::kMatrix, 2}, {SdpBlockType::kMatrix, 2},
              {SdpBlockType::kDiagonal, 1}};
  p.c = {s.c.topLeftCorner(r, r), Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(1, 1)};
  SdpConstraint trace{p.EmptyBlocks(), 1.0};
  trace.a[0] = Eigen::MatrixXd::Identity(r, r);
  trace.a[3] = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.constraints.push_back(trace);
  for (int t = 0; t < 2; ++t) {
    const double u0 = s.weight[t] * kLn2;
    p.c[1 + t](0, 0) = -1.0 / kLn2;
    SdpConstraint one{p.EmptyBlocks(), 1.0};
    one.a[1 + t] = Eigen::MatrixXd::Zero(2, 2);
    one.a[1 + t](0, 1) = 0.5;
    p.constraints.push_back(one);
    SdpConstraint lin{p.EmptyBlocks(), s.offset[t] / u0};
    lin.a[0] = -s.a[t].topLeftCorner(r, r) / u0;
    lin.a[1 + t] = Eigen::MatrixXd::Zero(2, 2);
    lin.a[1 + t](1, 1) = 1.0;
    p.constraints.push_back(lin);
  }
  return p;
}

Eigen::Matrix2d Sym(const Eigen::Matrix2d& m) { return 0.5 * (m + m.transpose()); }

// A random surrogate as the beam block makes them: rank-one real A_t = a_t h h^T
// (h_u = (alpha, 0), h_e any), jamming-to-noise up to 1e5, the tangent terms
// and the minorants' weights at a random current beam, a power price
// 1e-3 .. 10 (or 0).
BeamSurrogate RandomSurrogate(std::mt19937_64& rng, int dim) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::Vector2d hu(std::exp(g(rng)), 0.0), he(std::exp(g(rng)) * (u(rng) < 0.5 ? -1 : 1), std::exp(g(rng)));
  if (dim == 1) he(1) = 0.0;
  const double au = std::pow(10.0, 5 * u(rng)), ae = std::pow(10.0, 5 * u(rng));
  const double snr_u = std::pow(10.0, 3 * u(rng)), snr_e = std::pow(10.0, 3 * u(rng));
  const double xu0 = u(rng) * hu.squaredNorm(), xe0 = u(rng) * he.squaredNorm();
  const double mu = u(rng) < 0.1 ? 0.0 : std::pow(10.0, -3 + 4 * u(rng));
  BeamSurrogate s;
  s.dim = dim;
  const double d2 = au / (kLn2 * (1 + au * xu0)), d3 = ae / (kLn2 * (1 + snr_e + ae * xe0));
  s.c = Sym(-d2 * hu * hu.transpose() - d3 * he * he.transpose() - mu * Eigen::Matrix2d::Identity());
  s.a[0] = Sym(au * hu * hu.transpose());
  s.a[1] = Sym(ae * he * he.transpose());
  s.offset = {1 + snr_u, 1.0};
  s.weight = {(1 + snr_u + au * xu0) / kLn2, (1 + ae * xe0) / kLn2};
  return s;
}

// CSDP is the reference: on 2 000 random instances the barrier's optimum
// is within CSDP's tolerances (relative gap and primal infeasibility 1e-8,
// relative to 1 + |value|) of CSDP's (the barrier's own gap, nu tau, is
// 3e-12 |F|); its Y is feasible (PSD, tr Y <= 1).
TEST(BeamSurrogate, SameOptimumAsCsdpOnRandomInstances) {
  std::mt19937_64 rng(20261220);
  double worst = 0.0;
  int compared = 0, barrier_higher = 0;
  for (int i = 0; i < 2000; ++i) {
    const BeamSurrogate s = RandomSurrogate(rng, i % 5 == 0 ? 1 : 2);
    const BeamSurrogateSolution b = SolveBeamSurrogate(s);
    ASSERT_TRUE(b.converged) << "instance " << i;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(b.y);
    EXPECT_GE(eig.eigenvalues().minCoeff(), 0.0) << "instance " << i;
    EXPECT_LE(b.y.trace(), 1.0) << "instance " << i;
    const SdpSolution c = SolveSdp(AsSdp(s));
    ASSERT_TRUE(c.usable()) << "instance " << i << ": CSDP code " << c.csdp_code;
    const double fc = BeamSurrogateObjective(s, c.x[0]);
    const double scale = 1.0 + std::abs(fc);
    EXPECT_LE(std::abs(b.objective - fc), 1e-8 * scale) << "instance " << i;
    if (b.objective >= fc) ++barrier_higher;
    worst = std::max(worst, std::abs(b.objective - fc) / scale);
    ++compared;
  }
  EXPECT_EQ(compared, 2000);
  std::printf("[ surrogate ] largest |barrier - CSDP| / (1 + |F|) over %d instances: %.3g; barrier >= CSDP in %d\n",
              compared, worst, barrier_higher);
}

// By hand, r = 1 with no second term: maximize -m y - k / (c + a y) on
// [0, 1]: stationary at c + a y = sqrt(k a / m), here y* = (sqrt(4 * 2 / 0.5) - 1) / 2 = 1.5,
// beyond the trace limit, so y* = 1.
TEST(BeamSurrogate, OneDimensionalOptimaByHand) {
  BeamSurrogate s;
  s.dim = 1;
  s.a[0](0, 0) = 2.0;
  s.offset = {1.0, 1.0};
  s.weight = {4.0, 0.0};
  s.c(0, 0) = -0.5;
  EXPECT_NEAR(SolveBeamSurrogate(s).y(0, 0), 1.0, 1e-10);
  s.c(0, 0) = -16.0;  // F'(0) = -16 + 4 * 2 < 0: y* = 0
  EXPECT_NEAR(SolveBeamSurrogate(s).y(0, 0), 0.0, 1e-10);
  s.c(0, 0) = -2.0;  // c + a y = sqrt(4 * 2 / 2) = 2: y* = 0.5, inside
  EXPECT_NEAR(SolveBeamSurrogate(s).y(0, 0), 0.5, 1e-9);
  s.dim = 3;
  test_support::ExpectBug([&] { (void)SolveBeamSurrogate(s); });
}

// The beam block with either solver: the same SEE on the paper's straight
// path to the solvers' accuracy (each slot's optimum to 1e-8 relative, the
// AO's own stop at 1e-4: docs/performance.md), and the bound never falls.
TEST(BeamSurrogate, BeamBlockGivesTheSameSeeWithEitherSolver) {
  const Scenario sc = PaperScenario();
  const SlotScorer scorer(MakeWorld(sc));
  const Plan plan = DirectPathPlan(sc);
  BeamBlockOptions csdp, barrier;
  csdp.solver = BeamBlockOptions::Solver::kCsdp;
  barrier.solver = BeamBlockOptions::Solver::kBarrier;
  BeamBlockReport rc, rb;
  (void)OptimizeBeams(scorer, plan, csdp, &rc);
  (void)OptimizeBeams(scorer, plan, barrier, &rb);
  ASSERT_TRUE(rc.ok && rb.ok) << rc.status << " / " << rb.status;
  EXPECT_EQ(rb.barrier_fallbacks, 0);  // every barrier solve converged
  EXPECT_NEAR(rb.see_final_bit_per_hz_per_j, rc.see_final_bit_per_hz_per_j, 1e-6 * rc.see_final_bit_per_hz_per_j);
  for (std::size_t i = 1; i < rb.see_history.size(); ++i) EXPECT_GE(rb.see_history[i], rb.see_history[i - 1]);
  std::printf("[ beam block ] SEE %.9g (CSDP, %d solves, %d rank one, %d randomized, %d Dinkelbach) vs %.9g (barrier, "
              "%d solves, %d rank one, %d randomized, %d Dinkelbach)\n",
              rc.see_final_bit_per_hz_per_j, rc.sdp_solves, rc.rank_one_exact, rc.randomized, rc.dinkelbach_iterations,
              rb.see_final_bit_per_hz_per_j, rb.sdp_solves, rb.rank_one_exact, rb.randomized, rb.dinkelbach_iterations);
  BeamBlockOptions bad = barrier;
  bad.reduce_to_span = false;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

// The AO planners take beam_solver=csdp|barrier; anything else names both.
TEST(BeamSurrogate, TheAoOptionNamesBothSolvers) {
  EXPECT_NO_THROW((void)MakeBuiltInPlanner("proposed", {{"beam_solver", "barrier"}}));
  try {
    (void)MakeBuiltInPlanner("proposed", {{"beam_solver", "ipopt"}});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("beam_solver=ipopt (valid: csdp, barrier)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace uavsec
