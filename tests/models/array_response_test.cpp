#include "models/array_response.hpp"
#include "tests/models/expect_bug.hpp"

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
