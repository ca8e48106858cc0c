#include "planners/ao/beam_transport.hpp"

#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "models/plan.hpp"
#include "models/scenario.hpp"
#include "planners/direct_path.hpp"
#include "tests/models/expect_bug.hpp"

namespace uavsec {
namespace {

// A beam in slot n's span of (g_user, g_eve) plus a part outside it, the
// kinds of beam the blocks carry (the beam block's lie in the span).
Eigen::VectorXcd SomeBeam(const SlotScorer& scorer, const PlanRow& row, std::mt19937& rng, double outside) {
  Eigen::VectorXcd g_user, g_eve;
  scorer.ResponsesToUserAndEve(row.q_m, row.phi_rad, g_user, g_eve);
  std::normal_distribution<double> z;
  const std::complex<double> a(z(rng), z(rng)), b(z(rng), z(rng));
  Eigen::VectorXcd w = a * g_user + b * g_eve;
  for (Eigen::Index k = 0; k < w.size(); ++k) w(k) += outside * std::complex<double>(z(rng), z(rng));
  return w / w.norm() * 0.8;
}

struct Fixture {
  Scenario s = PaperScenario();
  SlotScorer scorer{MakeWorld(s)};
  Plan plan = DirectPathPlan(s);
};

TEST(BeamTransport, SameGeometryGivesTheSameBeam) {
  Fixture f;
  std::mt19937 rng(7);
  for (const int n : {1, 17, 40}) {
    PlanRow row = f.plan.rows[n];
    row.w = SomeBeam(f.scorer, row, rng, 0.3);
    const Eigen::VectorXcd w = TransportBeam(f.scorer, row, row.q_m, row.phi_rad);
    EXPECT_LE((w - row.w).norm(), 1e-14 * row.w.norm()) << "slot " << n;
  }
}

TEST(BeamTransport, KeepsTheUserGainAndNeverLengthensTheBeam) {
  // |g_user^H w| = |g_user| |c_u|, and every element of a planar array's
  // response has modulus 1 (|g_user| = sqrt(K) everywhere): the user's gain
  // survives any move. The eve's changes; |w| only shrinks.
  Fixture f;
  std::mt19937 rng(11);
  for (const int n : {3, 20, 33}) {
    PlanRow row = f.plan.rows[n];
    for (const double outside : {0.0, 0.5}) {
      row.w = SomeBeam(f.scorer, row, rng, outside);
      const Eigen::Vector3d q_to = row.q_m + Eigen::Vector3d(4.0, -3.0, 0.0);
      const Eigen::Vector3d phi_to = row.phi_rad + Eigen::Vector3d(0.07, 0.0, -0.05);
      const Eigen::VectorXcd w = TransportBeam(f.scorer, row, q_to, phi_to);
      Eigen::VectorXcd gu0, ge0, gu1, ge1;
      f.scorer.ResponsesToUserAndEve(row.q_m, row.phi_rad, gu0, ge0);
      f.scorer.ResponsesToUserAndEve(q_to, phi_to, gu1, ge1);
      EXPECT_LE(w.norm(), row.w.norm() * (1.0 + 1e-15));
      if (outside == 0.0) {
        EXPECT_NEAR(std::abs(gu1.dot(w)), std::abs(gu0.dot(row.w)), 1e-12 * std::abs(gu0.dot(row.w)));
        EXPECT_NEAR(w.norm(), row.w.norm(), 1e-14);  // in the span: rotated, not rescaled
      }
    }
  }
}

TEST(BeamTransport, ZeroBeamStaysZero) {
  Fixture f;
  PlanRow row = f.plan.rows[5];
  row.w = Eigen::VectorXcd::Zero(row.w.size());
  EXPECT_EQ(TransportBeam(f.scorer, row, row.q_m + Eigen::Vector3d(1.0, 1.0, 0.0), row.phi_rad).squaredNorm(), 0.0);
}

TEST(BeamTransport, CachedCoordinatesGiveTheSameBeamsToTheBit) {
  // The angle block transports from coordinates built once per step; the
  // plans must not depend on whether the bases were cached.
  Fixture f;
  std::mt19937 rng(3);
  Plan from = f.plan;
  for (int n = 1; n <= from.num_slots(); ++n) from.rows[n].w = SomeBeam(f.scorer, from.rows[n], rng, n % 3 == 0 ? 0.2 : 0.0);
  Plan to = from;
  for (int n = 1; n <= to.num_slots(); ++n) {
    to.rows[n].q_m.x() += 0.5 * std::sin(n);
    to.rows[n].phi_rad.x() += 0.01 * std::cos(n);
  }
  Plan direct = to, cached = to;
  TransportBeams(f.scorer, from, direct);
  TransportBeams(f.scorer, BeamCoordinatesOf(f.scorer, from), cached);
  for (int n = 1; n <= to.num_slots(); ++n) {
    ASSERT_EQ(direct.rows[n].w, cached.rows[n].w) << "slot " << n;
    EXPECT_NE(direct.rows[n].w, from.rows[n].w) << "slot " << n;  // it did move
  }
  const std::vector<BeamCoordinates> c = BeamCoordinatesOf(f.scorer, from);
  EXPECT_EQ(c.size(), from.rows.size());
  const PlanRow& r = to.rows[12];
  EXPECT_EQ(c[12].At(f.scorer, r.q_m, r.phi_rad), TransportBeam(f.scorer, from.rows[12], r.q_m, r.phi_rad));
}

TEST(BeamTransport, PlansOfDifferentLengthAreABug) {
  Fixture f;
  Plan shorter = f.plan;
  shorter.rows.pop_back();
  test_support::ExpectBug([&] { TransportBeams(f.scorer, f.plan, shorter); });
  test_support::ExpectBug([&] { TransportBeams(f.scorer, BeamCoordinatesOf(f.scorer, f.plan), shorter); });
}

}  // namespace
}  // namespace uavsec
