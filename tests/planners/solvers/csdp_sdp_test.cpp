#include "planners/solvers/csdp_sdp.hpp"
#include "tests/models/expect_bug.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

namespace uavsec {
namespace {

// max tr(C X) s.t. tr X = 1, X >= 0 is lambda_max(C), attained at v v^T.
SdpProblem MaxEigenvalueProblem(const Eigen::MatrixXd& c) {
  SdpProblem p;
  p.shapes = {{SdpBlockType::kMatrix, static_cast<int>(c.rows())}};
  p.c = {c};
  p.constraints = {{{Eigen::MatrixXd::Identity(c.rows(), c.cols())}, 1.0}};
  return p;
}

using test_support::ExpectBug;

TEST(CsdpSdp, TraceOneGivesLargestEigenvalue) {
  Eigen::MatrixXd c(3, 3);
  c << 2, 1, 0,  //
      1, 2, 0,   //
      0, 0, 1;   // eigenvalues 3, 1, 1; v_max = (1, 1, 0) / sqrt 2
  const SdpSolution s = SolveSdp(MaxEigenvalueProblem(c));
  ASSERT_EQ(s.status, SdpStatus::kOptimal) << s.csdp_code;
  EXPECT_NEAR(s.primal_objective, 3.0, 1e-7);
  EXPECT_NEAR(s.dual_objective, 3.0, 1e-7);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(3, 3);
  expected.topLeftCorner(2, 2).setConstant(0.5);
  EXPECT_LT((s.x[0] - expected).norm(), 1e-6);
  // The dual of tr X = 1 is lambda_max too.
  EXPECT_NEAR(s.y[0], 3.0, 1e-7);
}

TEST(CsdpSdp, RandomSymmetricMatchesEigenSolver) {
  Eigen::MatrixXd m(6, 6);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) m(i, j) = std::sin(1.0 + 3 * i + 7 * j);  // fixed, asymmetric
  }
  const Eigen::MatrixXd c = m + m.transpose();
  const double lambda_max = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(c).eigenvalues().maxCoeff();
  const SdpSolution s = SolveSdp(MaxEigenvalueProblem(c));
  ASSERT_TRUE(s.usable());
  EXPECT_NEAR(s.primal_objective, lambda_max, 1e-6 * (1.0 + std::abs(lambda_max)));
}

TEST(CsdpSdp, LpBlockAloneIsAnLp) {
  // max x1 + 2 x2 s.t. x1 + x2 + x3 = 1, x1 - x3 = 0.2 (x >= 0): x2 = 0.8 - 2 x3,
  // x1 = 0.2 + x3, objective 1.8 - 3 x3 -> x = (0.2, 0.8, 0), value 1.8.
  SdpProblem p;
  p.shapes = {{SdpBlockType::kDiagonal, 3}};
  p.c = {Eigen::Vector3d(1, 2, 0)};
  p.constraints = {{{Eigen::Vector3d(1, 1, 1)}, 1.0}, {{Eigen::Vector3d(1, 0, -1)}, 0.2}};
  const SdpSolution s = SolveSdp(p);
  ASSERT_EQ(s.status, SdpStatus::kOptimal);
  EXPECT_NEAR(s.primal_objective, 1.8, 1e-7);
  EXPECT_NEAR(s.x[0](0, 0), 0.2, 1e-6);
  EXPECT_NEAR(s.x[0](1, 0), 0.8, 1e-6);
  EXPECT_NEAR(s.x[0](2, 0), 0.0, 1e-6);
}

// CSDP's example.c (two matrix blocks and a diagonal block): optimum 2.75.
// With `empty_zeros` every zero block of a constraint is left empty.
SdpProblem CsdpExample(bool empty_zeros) {
  SdpProblem p;
  p.shapes = {{SdpBlockType::kMatrix, 2}, {SdpBlockType::kMatrix, 3}, {SdpBlockType::kDiagonal, 2}};
  Eigen::Matrix2d c1;
  c1 << 2, 1, 1, 2;
  Eigen::Matrix3d c2;
  c2 << 3, 0, 1, 0, 2, 0, 1, 0, 3;
  p.c = {c1, c2, Eigen::Vector2d(0, 0)};
  SdpConstraint a1{empty_zeros ? p.EmptyBlocks() : p.ZeroBlocks(), 1.0};
  a1.a[0] = (Eigen::Matrix2d() << 3, 1, 1, 3).finished();
  a1.a[2] = Eigen::Vector2d(1, 0);
  SdpConstraint a2{empty_zeros ? p.EmptyBlocks() : p.ZeroBlocks(), 2.0};
  a2.a[1] = (Eigen::Matrix3d() << 3, 0, 1, 0, 4, 0, 1, 0, 5).finished();
  a2.a[2] = Eigen::Vector2d(0, 1);
  p.constraints = {a1, a2};
  return p;
}

TEST(CsdpSdp, MixedBlocksMatchCsdpExample) {
  const SdpProblem p = CsdpExample(false);
  const SdpSolution s = SolveSdp(p);
  ASSERT_EQ(s.status, SdpStatus::kOptimal);
  EXPECT_NEAR(s.primal_objective, 2.75, 1e-7);
  EXPECT_NEAR(s.dual_objective, 2.75, 1e-7);
  // Feasibility of the returned X.
  EXPECT_NEAR((p.constraints[0].a[0].cwiseProduct(s.x[0])).sum() + s.x[2](0, 0), 1.0, 1e-7);
  EXPECT_GE(s.x[2].minCoeff(), -1e-12);
}

TEST(CsdpSdp, EmptyConstraintBlocksStandForZero) {
  // The same example with every zero block left empty: the same optimum.
  SdpProblem p = CsdpExample(true);
  const SdpSolution s = SolveSdp(p);
  ASSERT_EQ(s.status, SdpStatus::kOptimal);
  EXPECT_NEAR(s.primal_objective, 2.75, 1e-7);
  // All blocks empty is still "no nonzero entry".
  p.constraints = {{p.EmptyBlocks(), 1.0}};
  ExpectBug([&] { SolveSdp(p); });
}

TEST(CsdpSdp, InfeasibleAndUnboundedAreReported) {
  SdpProblem infeasible;  // x = -1 with x >= 0
  infeasible.shapes = {{SdpBlockType::kDiagonal, 1}};
  infeasible.c = {Eigen::MatrixXd::Constant(1, 1, 1.0)};
  infeasible.constraints = {{{Eigen::MatrixXd::Constant(1, 1, 1.0)}, -1.0}};
  const SdpSolution a = SolveSdp(infeasible);
  EXPECT_EQ(a.status, SdpStatus::kPrimalInfeasible) << a.csdp_code;
  EXPECT_EQ(a.csdp_code, 1);
  EXPECT_FALSE(a.usable());

  SdpProblem unbounded;  // max x1 s.t. x1 - x2 = 0
  unbounded.shapes = {{SdpBlockType::kDiagonal, 2}};
  unbounded.c = {Eigen::Vector2d(1, 0)};
  unbounded.constraints = {{{Eigen::Vector2d(1, -1)}, 0.0}};
  const SdpSolution b = SolveSdp(unbounded);
  EXPECT_EQ(b.status, SdpStatus::kDualInfeasible) << b.csdp_code;
  EXPECT_EQ(ToString(b.status), "dual_infeasible");
}

TEST(CsdpSdp, MalformedProblemsThrowBeforeCsdpCanExit) {
  Eigen::Matrix2d asym;
  asym << 1, 2, 0, 1;
  try {
    SolveSdp(MaxEigenvalueProblem(asym));
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    FAIL() << "a malformed problem read as bad input (exit 2): " << e.what();
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("SolveSdp: C block 1 is not symmetric"), std::string::npos) << e.what();
  }
  SdpProblem empty = MaxEigenvalueProblem(Eigen::Matrix2d::Identity());
  empty.constraints.push_back({{Eigen::Matrix2d::Zero()}, 0.0});
  ExpectBug([&] { SolveSdp(empty); });
  SdpProblem wrong = MaxEigenvalueProblem(Eigen::Matrix2d::Identity());
  wrong.constraints[0].a[0] = Eigen::Matrix3d::Identity();
  ExpectBug([&] { SolveSdp(wrong); });
  SdpProblem none = MaxEigenvalueProblem(Eigen::Matrix2d::Identity());
  none.constraints.clear();
  ExpectBug([&] { SolveSdp(none); });
}

TEST(CsdpSdp, NeverPrintsEvenWithParamFileInWorkingDirectory) {
  // CSDP's easy_sdp reads ./param.csdp; the adapter must ignore it.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("uavsec_csdp_param_test." + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "param.csdp") << "printlevel=3\nmaxiter=1\n";
  const std::filesystem::path old = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  testing::internal::CaptureStdout();
  SdpSolution s;
  try {
    s = SolveSdp(MaxEigenvalueProblem(Eigen::Vector3d(1, 4, 2).asDiagonal().toDenseMatrix()));
  } catch (...) {
    testing::internal::GetCapturedStdout();
    std::filesystem::current_path(old);
    throw;
  }
  const std::string out = testing::internal::GetCapturedStdout();
  std::filesystem::current_path(old);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(out, "");
  EXPECT_EQ(s.status, SdpStatus::kOptimal);  // maxiter=1 from the file would fail
  EXPECT_NEAR(s.primal_objective, 4.0, 1e-7);
}

TEST(CsdpSdp, OptionsValidate) {
  EXPECT_NO_THROW(SdpOptions{}.Validate());
  SdpOptions bad;
  bad.objtol = -1.0;
  bad.max_iterations = 0;
  try {
    bad.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("objtol = -1"), std::string::npos) << m;
    EXPECT_NE(m.find("max_iterations = 0"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace uavsec
