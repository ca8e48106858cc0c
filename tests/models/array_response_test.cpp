#include "models/array_response.hpp"
#include "tests/models/expect_bug.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

using cd = std::complex<double>;

TEST(ArrayResponseTest, ElementIndexIsRowMajorWithHalfWavelengthSpacing) {
  const UniformPlanarArray a(4, 4);
  // k = a * ny + b: k = 6 is (a, b) = (1, 2).
  EXPECT_TRUE(a.ElementPosition_m(6, 0.01).isApprox(Eigen::Vector3d(0.005, 0.01, 0.0)));
  EXPECT_EQ(a.size(), 16);
}

TEST(ArrayResponseTest, ResponseOfTwoByTwoByHand) {
  // u = (0.5, 1, .): g_(a,b) = exp(j pi (0.5 a + b)) -> [1, -1, j, -j].
  const Eigen::VectorXcd g = UniformPlanarArray(2, 2).Response(0.5, 1.0);
  EXPECT_NEAR(std::abs(g[0] - cd(1, 0)), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(g[1] - cd(-1, 0)), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(g[2] - cd(0, 1)), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(g[3] - cd(0, -1)), 0.0, 1e-15);
}

TEST(ArrayResponseTest, BroadsideResponseIsAllOnes) {
  EXPECT_TRUE(UniformPlanarArray(3, 5).Response(0.0, 0.0).isApprox(Eigen::VectorXcd::Ones(15)));
}

TEST(ArrayResponseTest, FastGainEqualsExplicitInnerProduct) {
  // Two independent computations of g^H w (MuJoCo's MultiRayEqualsSingleRay idea).
  std::mt19937 rng(7);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (auto [nx, ny] : {std::pair{1, 1}, std::pair{4, 1}, std::pair{4, 4}, std::pair{3, 7}, std::pair{8, 8}}) {
    const UniformPlanarArray a(nx, ny);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXcd w(a.size());
      for (auto& x : w) x = {n01(rng), n01(rng)};
      const double ux = unit(rng), uy = unit(rng);
      const cd explicit_gain = a.Response(ux, uy).dot(w);  // Eigen's dot conjugates the first argument
      EXPECT_NEAR(std::abs(a.Gain(ux, uy, w.data()) - explicit_gain), 0.0, 1e-12 * std::abs(explicit_gain) + 1e-13);
    }
  }
}

TEST(ArrayResponseTest, GainDerivativesMatchCentralDifferences) {
  // First derivatives against central differences of Gain(), second ones
  // against central differences of the analytic first ones. With step h the
  // truncation error is h^2 / 6 times the third derivative, and every
  // derivative of order m of sum_k conj(g_k) w_k is bounded by
  // B_m = |w|_1 (pi s)^m (s = nx + ny - 2, the largest a + b): h = 1e-5
  // gives h^2 / 6 (pi s)^2 <= 3.3e-8 B_m for 8 x 8, and rounding adds
  // 1e-16 B_0 / h. So 1e-6 B_m holds with margin, while a wrong sign or
  // factor errs by about B_m / sqrt(K).
  std::mt19937 rng(11);
  std::normal_distribution<double> n01;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double h = 1e-5;
  for (auto [nx, ny] : {std::pair{1, 1}, std::pair{4, 1}, std::pair{4, 4}, std::pair{3, 7}, std::pair{8, 8}}) {
    const UniformPlanarArray a(nx, ny);
    const double s = std::max(nx + ny - 2, 1);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXcd w(a.size());
      for (auto& x : w) x = {n01(rng), n01(rng)};
      const double b0 = w.cwiseAbs().sum(), b1 = b0 * std::numbers::pi * s, b2 = b1 * std::numbers::pi * s;
      const double ux = unit(rng), uy = unit(rng);
      const UniformPlanarArray::GainJet j = a.GainWithDerivatives(ux, uy, w.data());
      EXPECT_NEAR(std::abs(j.g - a.Gain(ux, uy, w.data())), 0.0, 1e-13 * b0);
      const cd fx = (a.Gain(ux + h, uy, w.data()) - a.Gain(ux - h, uy, w.data())) / (2 * h);
      const cd fy = (a.Gain(ux, uy + h, w.data()) - a.Gain(ux, uy - h, w.data())) / (2 * h);
      EXPECT_NEAR(std::abs(j.g_x - fx), 0.0, 1e-6 * b1) << nx << "x" << ny;
      EXPECT_NEAR(std::abs(j.g_y - fy), 0.0, 1e-6 * b1) << nx << "x" << ny;
      const UniformPlanarArray::GainJet xp = a.GainWithDerivatives(ux + h, uy, w.data()),
                                        xm = a.GainWithDerivatives(ux - h, uy, w.data()),
                                        yp = a.GainWithDerivatives(ux, uy + h, w.data()),
                                        ym = a.GainWithDerivatives(ux, uy - h, w.data());
      EXPECT_NEAR(std::abs(j.g_xx - (xp.g_x - xm.g_x) / (2 * h)), 0.0, 1e-6 * b2) << nx << "x" << ny;
      EXPECT_NEAR(std::abs(j.g_xy - (yp.g_x - ym.g_x) / (2 * h)), 0.0, 1e-6 * b2) << nx << "x" << ny;
      EXPECT_NEAR(std::abs(j.g_xy - (xp.g_y - xm.g_y) / (2 * h)), 0.0, 1e-6 * b2) << nx << "x" << ny;
      EXPECT_NEAR(std::abs(j.g_yy - (yp.g_y - ym.g_y) / (2 * h)), 0.0, 1e-6 * b2) << nx << "x" << ny;
    }
  }
  // By hand: one element at (a, b) = (1, 0), w = 1, u = 0: g = 1,
  // g_x = -j pi, g_xx = -pi^2, and nothing depends on u_y.
  Eigen::VectorXcd w = Eigen::VectorXcd::Zero(2);
  w[1] = 1.0;
  const UniformPlanarArray::GainJet j = UniformPlanarArray(2, 1).GainWithDerivatives(0.0, 0.0, w.data());
  EXPECT_NEAR(std::abs(j.g - cd(1, 0)), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(j.g_x - cd(0, -std::numbers::pi)), 0.0, 1e-15);
  EXPECT_NEAR(std::abs(j.g_xx - cd(-std::numbers::pi * std::numbers::pi, 0)), 0.0, 1e-14);
  EXPECT_EQ(j.g_y, cd(0, 0));
  EXPECT_EQ(j.g_xy, cd(0, 0));
  EXPECT_EQ(j.g_yy, cd(0, 0));
}

TEST(ArrayResponseTest, MrtGainIsTheNumberOfElements) {
  const UniformPlanarArray bs(4, 1);
  const Eigen::VectorXcd g = bs.Response(0.3, 0.0);
  const Eigen::VectorXcd w = MrtBeam(g);
  EXPECT_NEAR(w.norm(), 1.0, 1e-15);
  EXPECT_NEAR(std::norm(bs.Gain(0.3, 0.0, w.data())), 4.0, 1e-13);
}

TEST(ArrayResponseTest, RejectsEmptyArray) {
  test_support::ExpectBug([] { UniformPlanarArray(0, 4); });
  test_support::ExpectBug([] { UniformPlanarArray(4, -1); });
}

}  // namespace
}  // namespace uavsec
