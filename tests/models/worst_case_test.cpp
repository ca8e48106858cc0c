#include "models/worst_case.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "models/rotation.hpp"
#include "tests/models/eve_disk_helpers.hpp"

namespace uavsec {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::GridMax;
using testing::RandomBeam;

// Largest rate over 4000 random points of the disk: uniform (sqrt radius),
// every tenth on the boundary.
double SampledMax(const SlotScorer& scorer, const SlotState& slot, std::mt19937& rng) {
  const Scenario& s = scorer.scenario();
  const Eigen::Vector2d c = s.eve.nominal_position_m.head<2>();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double best = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const double r = k % 10 == 0 ? s.eve.radius_m : s.eve.radius_m * std::sqrt(unit(rng));
    const double a = 2 * kPi * unit(rng);
    best = std::max(best, scorer.EveRate_bps_per_hz(slot, c.x() + r * std::cos(a), c.y() + r * std::sin(a)));
  }
  return best;
}

TEST(WorstCaseTest, PointDiskIsThePointRate) {
  Scenario s = PaperScenario();
  s.eve.radius_m = 0.0;
  const SlotScorer scorer(MakeWorld(s));
  std::mt19937 rng(1);
  const SlotState slot = scorer.PrepareSlot({50, 20, 50}, {0.3, 0, 0.2}, RandomBeam(16, rng));
  WorstCaseSearch search(scorer);
  const WorstCaseResult r = search.Find(slot);
  // The search evaluates through the batched kernels, which agree with the
  // scalar scorer to 1e-12 relative (models/eve_batch.hpp).
  const double want = scorer.EveRate_bps_per_hz(slot, 150, 100);
  EXPECT_NEAR(r.rate_bps_per_hz, want, 1e-12 * want);
}

TEST(WorstCaseTest, NeverBelowTheRateAtAnySampledPointOfTheDisk) {
  // Property: the worst case is a maximum over Theta, so no sample may beat it.
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  WorstCaseSearch search(scorer);
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::Vector2d c = s.eve.nominal_position_m.head<2>();
  for (int trial = 0; trial < 12; ++trial) {
    const Eigen::Vector3d q_J(-100 + 400 * unit(rng), -50 + 200 * unit(rng), 50);
    const Eigen::Vector3d phi(kPi * (unit(rng) - 0.5), 0, kPi * (unit(rng) - 0.5));
    const Eigen::VectorXcd w = trial % 4 == 0 ? Eigen::VectorXcd::Zero(16) : RandomBeam(16, rng);
    const SlotState slot = scorer.PrepareSlot(q_J, phi, w);
    const WorstCaseResult worst = search.Find(slot);
    EXPECT_LE((worst.position_m - c).norm(), s.eve.radius_m + 1e-9);
    EXPECT_NEAR(worst.rate_bps_per_hz, scorer.EveRate_bps_per_hz(slot, worst.position_m.x(), worst.position_m.y()),
                1e-12);
    EXPECT_GE(worst.rate_bps_per_hz, SampledMax(scorer, slot, rng) - 1e-12) << "trial " << trial;
  }
}

TEST(WorstCaseTest, FindsAPlantedJammingNullThatAGridMisses) {
  // The eve rate never exceeds log2(1 + S(q) / sigma^2), the rate without
  // jamming; call its maximiser over the disk q*. A beam orthogonal to the
  // array response toward q* cancels the jamming there exactly, so the worst
  // case must be that unjammed maximum, reached at a needle-thin peak at q*.
  Scenario s = PaperScenario();
  s.jammer.power_w = 1000.0;  // jamming ~65 dB above noise away from nulls
  const SlotScorer scorer(MakeWorld(s));
  WorstCaseSearch search(scorer);
  const Eigen::Vector3d q_J(150, 100, 50), phi(0.2, 0, -0.3);
  const WorstCaseResult unjammed =
      search.Find(scorer.PrepareSlot(q_J, phi, Eigen::VectorXcd::Zero(16)));
  const Eigen::Vector3d q_star(unjammed.position_m.x(), unjammed.position_m.y(), 0);
  const Eigen::Vector3d u = ArrayOrientation(phi).transpose() * (q_star - q_J).normalized();
  const Eigen::VectorXcd g = scorer.ma_array().Response(u.x(), u.y());
  std::mt19937 rng(5);
  Eigen::VectorXcd w = RandomBeam(16, rng);
  w -= g * (g.dot(w) / g.squaredNorm());  // remove the component along g
  w /= w.norm();
  const SlotState slot = scorer.PrepareSlot(q_J, phi, w);
  ASSERT_LT(std::abs(scorer.ma_array().Gain(u.x(), u.y(), w.data())), 1e-12);
  const WorstCaseResult worst = search.Find(slot);
  EXPECT_NEAR(worst.rate_bps_per_hz, unjammed.rate_bps_per_hz, 1e-6);
  EXPECT_LE(worst.rate_bps_per_hz, unjammed.rate_bps_per_hz + 1e-9);
  EXPECT_GE(worst.jamming_zeros, 1);
  EXPECT_LT((worst.position_m - q_star.head<2>()).norm(), 0.01);
  // A 0.5 m grid does not see the needle (1 cm away the rate is already 0.1
  // bit lower, 10 cm away 3 bits): this is what the zero search is for.
  EXPECT_LT(GridMax(scorer, slot, 0.5, /*with_circle=*/false), unjammed.rate_bps_per_hz - 1.0);
}

TEST(WorstCaseTest, FindsBothZerosOfAClosePair) {
  // Two nulls planted 0.4 m apart (well inside one 2.65 m grid cell, where
  // their windings can cancel): the beam is orthogonal to the responses
  // toward both, so both are exact zeros and the rate at each is unjammed.
  Scenario s = PaperScenario();
  s.jammer.power_w = 1000.0;
  const SlotScorer scorer(MakeWorld(s));
  const Eigen::Vector3d q_J(150, 100, 50), phi(0.2, 0, -0.3);
  const Eigen::Matrix3d R = ArrayOrientation(phi);
  Eigen::MatrixXcd G(16, 2);
  const Eigen::Vector3d q1(138.20, 91.70, 0), q2(138.60, 91.70, 0);
  for (int c = 0; c < 2; ++c) {
    const Eigen::Vector3d u = R.transpose() * ((c ? q2 : q1) - q_J).normalized();
    G.col(c) = scorer.ma_array().Response(u.x(), u.y());
  }
  std::mt19937 rng(9);
  Eigen::VectorXcd w = RandomBeam(16, rng);
  // Project out span(G): w <- (I - G (G^H G)^-1 G^H) w.
  w -= G * (G.adjoint() * G).ldlt().solve(G.adjoint() * w);
  w /= w.norm();
  const SlotState slot = scorer.PrepareSlot(q_J, phi, w);
  const double r1 = scorer.EveRate_bps_per_hz(slot, q1.x(), q1.y());
  const double r2 = scorer.EveRate_bps_per_hz(slot, q2.x(), q2.y());
  WorstCaseSearch search(scorer);
  const WorstCaseResult worst = search.Find(slot);
  EXPECT_GE(worst.jamming_zeros, 2);
  EXPECT_GE(worst.rate_bps_per_hz, std::max(r1, r2) - 1e-9);
}

TEST(WorstCaseTest, MatchesADenseGridWithoutJamming) {
  // With w = 0 the rate is smooth; a 0.1 m grid is within 1e-4 of the maximum.
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  WorstCaseSearch search(scorer);
  for (const Eigen::Vector3d& q_J : {Eigen::Vector3d(-100, 0, 50), Eigen::Vector3d(150, 100, 50)}) {
    const SlotState slot = scorer.PrepareSlot(q_J, Eigen::Vector3d::Zero(), Eigen::VectorXcd::Zero(16));
    const double worst = search.Find(slot).rate_bps_per_hz;
    const double brute = GridMax(scorer, slot, 0.1);
    EXPECT_GE(worst, brute - 1e-12);
    EXPECT_LT(worst - brute, 1e-4);
  }
}

TEST(WorstCaseTest, MatchesAVeryDenseGridOnASmallDiskWithJamming) {
  Scenario s = PaperScenario();
  s.eve.radius_m = 4.0;
  const SlotScorer scorer(MakeWorld(s));
  WorstCaseSearch search(scorer);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 3; ++trial) {
    const SlotState slot = scorer.PrepareSlot({100.0 + 20 * trial, 50, 50}, {0.6, 0, 0.4 - 0.3 * trial},
                                              RandomBeam(16, rng));
    const WorstCaseResult worst = search.Find(slot);
    const double brute = GridMax(scorer, slot, 0.01);
    EXPECT_GE(worst.rate_bps_per_hz, brute - 1e-12);
    // Without a null in this small disk the maximum is smooth and the grid is close.
    if (worst.jamming_zeros == 0) {
      EXPECT_LT(worst.rate_bps_per_hz - brute, 1e-4);
    }
  }
}

TEST(WorstCaseTest, AnalyticRefinementAgreesWithDifferences) {
  // The two refinements over open ground (analytic derivatives with the
  // circle-basin memo and a float grid, the default; differences and a
  // double grid, robust's) on random slots of 2x2 to 8x8 panels at 10 W and
  // 1 kW: the same worst case to the accuracy study's bar (1e-9 bit/s/Hz;
  // measured 1.2e-12 over its 1800 slots), the analytic one never lower by
  // more than that, and fewer evaluations in all.
  WorstCaseOptions differences;
  differences.analytic_refinement = false;
  for (const double power_w : {10.0, 1000.0}) {
    for (const int side : {2, 4, 8}) {
      Scenario s = PaperScenario();
      s.jammer.nx = s.jammer.ny = side;
      s.jammer.power_w = power_w;
      const SlotScorer scorer(MakeWorld(s));
      WorstCaseSearch analytic(scorer), by_differences(scorer, differences);
      std::mt19937 rng(9);
      std::uniform_real_distribution<double> u(0, 1);
      long evaluations_analytic = 0, evaluations_differences = 0;
      for (int t = 0; t < 40; ++t) {
        const Eigen::Vector3d q(-100 + 400 * u(rng), -100 + 300 * u(rng), 50);
        const Eigen::Vector3d phi(kPi * (u(rng) - 0.5), 0, kPi * (u(rng) - 0.5));
        const double norm = u(rng);
        const SlotState slot = scorer.PrepareSlot(q, phi, norm * RandomBeam(side * side, rng));
        const WorstCaseResult a = analytic.Find(slot), b = by_differences.Find(slot);
        EXPECT_NEAR(a.rate_bps_per_hz, b.rate_bps_per_hz, 1e-9) << side << "x" << side << ", " << power_w << " W, slot " << t;
        // The analytic search's position has its rate (its value is the jet's, not the reference's).
        EXPECT_NEAR(scorer.EveRate_bps_per_hz(slot, a.position_m.x(), a.position_m.y()), a.rate_bps_per_hz, 1e-12);
        evaluations_analytic += a.evaluations;
        evaluations_differences += b.evaluations;
      }
      EXPECT_LT(evaluations_analytic, evaluations_differences) << side << "x" << side << ", " << power_w << " W";
    }
  }
}

TEST(WorstCaseTest, OptionsDefaultsValidate) {
  EXPECT_NO_THROW(WorstCaseOptions{}.Validate());
  WorstCaseOptions o;
  o.tolerance_m = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace uavsec

namespace uavsec {
namespace {

// A 20 m block between the BS and the south-west of the eve disk: it
// shadows the BS -> eve links toward directions 20.6 to 45 degrees, which
// include the disk's point nearest the BS (where the open-ground worst case
// without jamming lies).
Scenario ShadowedDisk() {
  Scenario s = PaperScenario();
  s.environment.boxes.push_back({{70.0, 30.0}, {80.0, 70.0}, 20.0});
  return s;
}

TEST(WorstCaseTest, HonoursBlockageOfTheBsEveLinks) {
  const Scenario open = PaperScenario(), city = ShadowedDisk();
  const SlotScorer open_scorer(MakeWorld(open)), city_scorer(MakeWorld(city));
  ASSERT_NE(city_scorer.environment(), nullptr);
  WorstCaseSearch open_search(open_scorer), city_search(city_scorer);
  const Eigen::Vector3d q_B = city.base_station.position_m;
  std::mt19937 rng(7);
  for (const Eigen::Vector3d& q_J : {Eigen::Vector3d(-100, 0, 50), Eigen::Vector3d(150, 30, 50)}) {
    // No jamming: the eve's rate is the BS signal alone, attenuated by
    // 20 dB where the block is in the way.
    const SlotState open_slot = open_scorer.PrepareSlot(q_J, Eigen::Vector3d::Zero(), Eigen::VectorXcd::Zero(16));
    const SlotState city_slot = city_scorer.PrepareSlot(q_J, Eigen::Vector3d::Zero(), Eigen::VectorXcd::Zero(16));
    const WorstCaseResult o = open_search.Find(open_slot);
    const WorstCaseResult w = city_search.Find(city_slot);
    const auto ground = [](const Eigen::Vector2d& p) { return Eigen::Vector3d(p.x(), p.y(), 0.0); };
    // The open-ground worst point is in the shadow, so the city's worst case
    // must lie elsewhere, in line of sight, and be lower.
    ASSERT_TRUE(city_scorer.environment()->Blocked(q_B, ground(o.position_m)));
    EXPECT_FALSE(city_scorer.environment()->Blocked(q_B, ground(w.position_m)));
    EXPECT_LT(w.rate_bps_per_hz, o.rate_bps_per_hz);
    EXPECT_NEAR(w.rate_bps_per_hz, city_scorer.EveRate_bps_per_hz(city_slot, w.position_m.x(), w.position_m.y()),
                1e-12);
    // And it is still the maximum over the disk: no sampled point beats it.
    EXPECT_GE(w.rate_bps_per_hz, SampledMax(city_scorer, city_slot, rng) - 1e-12);
  }
}

// The link maps change how fast the search runs in a city, never what it
// finds: urban.yaml's buildings, UAV positions along and off the flight
// line, random beams (some with a null planted in the disk), the same
// answer, point and evaluation count, bit for bit, with and without them.
TEST(WorstCaseTest, LinkMapsDoNotChangeTheSearchInACity) {
  Scenario city = PaperScenario();
  city.environment.resolution_m = 1.0;
  city.environment.blocked_loss_db = 20.0;
  city.environment.boxes.push_back({{40.0, -15.0}, {70.0, 15.0}, 70.0});
  city.environment.boxes.push_back({{130.0, 35.0}, {190.0, 48.0}, 30.0});
  city.environment.boxes.push_back({{105.0, 135.0}, {120.0, 160.0}, 25.0});
  city.environment.cylinders.push_back({{230.0, -8.0}, 6.0, 60.0});
  const SlotScorer scorer(MakeWorld(city));
  WorstCaseOptions reference;
  reference.link_maps = false;
  // A city refines by differences whatever analytic_refinement says.
  WorstCaseOptions differences;
  differences.analytic_refinement = false;
  WorstCaseSearch with(scorer), without(scorer, reference), by_differences(scorer, differences);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int blocked_worst = 0;
  for (int k = 0; k < 24; ++k) {
    const Eigen::Vector3d q_J(-100.0 + 400.0 * u(rng), -30.0 + 150.0 * u(rng), 50.0);
    const Eigen::Vector3d phi(0.6 * (u(rng) - 0.5), 0.0, 2.0 * kPi * u(rng));
    Eigen::VectorXcd w = RandomBeam(16, rng);
    if (k % 3 == 0) {
      // Null the beam toward a random disk point: a needle peak to find.
      const SlotState probe = scorer.PrepareSlot(q_J, phi, w);
      const Eigen::Vector2d p = city.eve.nominal_position_m.head<2>() + 30.0 * Eigen::Vector2d(u(rng) - 0.5, u(rng) - 0.5);
      const std::complex<double> g = scorer.JammingArrayGain(probe, p.x(), p.y());
      const Eigen::VectorXcd e = Eigen::VectorXcd::Ones(16);
      const SlotState ones = scorer.PrepareSlot(q_J, phi, e);
      w -= (g / scorer.JammingArrayGain(ones, p.x(), p.y())) * e;
      w /= w.norm();
    }
    const SlotState slot = scorer.PrepareSlot(q_J, phi, w);
    const WorstCaseResult a = with.Find(slot), b = without.Find(slot), c = by_differences.Find(slot);
    EXPECT_EQ(a.sinr, b.sinr) << "slot " << k;
    EXPECT_EQ(a.sinr, c.sinr) << "slot " << k;
    EXPECT_EQ(a.position_m, c.position_m) << "slot " << k;
    EXPECT_EQ(a.evaluations, c.evaluations) << "slot " << k;
    EXPECT_EQ(a.position_m, b.position_m) << "slot " << k;
    EXPECT_EQ(a.evaluations, b.evaluations) << "slot " << k;
    EXPECT_EQ(a.jamming_zeros, b.jamming_zeros) << "slot " << k;
    const Eigen::Vector3d at(a.position_m.x(), a.position_m.y(), 0.0);
    blocked_worst += scorer.environment()->Blocked(q_J, at);
  }
  EXPECT_GT(blocked_worst, 0);  // some worst eves hide from the UAV behind a building
}

// One search over many slots gives what a fresh search gives each slot: in
// a city it carries its UAV link map's storage, its rays' memo and its
// workspace from slot to slot, and none of it may change a result. The UAV
// alternates between the two sides of a block beside the disk, so the same
// points (the lattice's, where ascents start) change between shadowed and
// clear from one slot to the next. (The memo's key is tested directly in
// ray_memo_test.cpp.)
TEST(WorstCaseTest, OneSearchOverManySlotsIsAFreshSearchPerSlot) {
  Scenario city = PaperScenario();
  city.environment.resolution_m = 1.0;
  city.environment.blocked_loss_db = 20.0;
  city.environment.boxes.push_back({{130.0, 35.0}, {190.0, 48.0}, 30.0});
  city.environment.boxes.push_back({{105.0, 135.0}, {120.0, 160.0}, 25.0});
  const SlotScorer scorer(MakeWorld(city));
  WorstCaseSearch reused(scorer);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::VectorXcd w = RandomBeam(16, rng);
  int changed = 0;
  double last_sinr = 0.0;
  for (int k = 0; k < 12; ++k) {
    const Eigen::Vector3d q_J(150.0 + 2.0 * (k / 2), k % 2 == 0 ? 20.0 : 70.0, 40.0);
    const SlotState slot = scorer.PrepareSlot(q_J, Eigen::Vector3d(0.1, 0.0, 0.3), w);
    const WorstCaseResult a = reused.Find(slot), b = WorstCaseSearch(scorer).Find(slot);
    EXPECT_EQ(a.sinr, b.sinr) << "slot " << k;
    EXPECT_EQ(a.position_m, b.position_m) << "slot " << k;
    EXPECT_EQ(a.evaluations, b.evaluations) << "slot " << k;
    changed += k > 0 && a.sinr != last_sinr;
    last_sinr = a.sinr;
  }
  EXPECT_GT(changed, 8);
}

// Without jamming, a city's worst eve stands on the circle at the edge of
// the block's BS shadow (ShadowedDisk): the rate rises along the circle
// toward the point nearest the BS and drops by the blockage loss inside
// the shadow. The search along the circle climbs onto that edge from the
// clear side: the edge, found by bisecting the ray's verdict to 1e-12 m,
// lies within 2 tolerances ahead of the result (the line search's best
// point is at most 2 tolerances from its final bracket's blocked end), and
// the result sees the BS.
TEST(WorstCaseTest, InACityTheWorstCaseOnTheCircleIsAShadowsEdgeToTheTolerance) {
  const Scenario city = ShadowedDisk();
  const SlotScorer scorer(MakeWorld(city));
  const Environment& env = *scorer.environment();
  const Eigen::Vector3d q_B = city.base_station.position_m;
  const Eigen::Vector2d c = city.eve.nominal_position_m.head<2>();
  const double r = city.eve.radius_m;
  auto on_circle = [&](double arc_m) {
    return Eigen::Vector3d(c.x() + r * std::cos(arc_m / r), c.y() + r * std::sin(arc_m / r), 0.0);
  };
  for (const double tol : {1e-6, 1e-4}) {
    WorstCaseOptions o;
    o.tolerance_m = tol;
    WorstCaseSearch search(scorer, o);
    for (const Eigen::Vector3d& q_J : {Eigen::Vector3d(-100, 0, 50), Eigen::Vector3d(150, 30, 50)}) {
      const SlotState slot = scorer.PrepareSlot(q_J, Eigen::Vector3d::Zero(), Eigen::VectorXcd::Zero(16));
      const WorstCaseResult w = search.Find(slot);
      ASSERT_NEAR((w.position_m - c).norm(), r, 1e-9);
      const double arc = r * std::atan2(w.position_m.y() - c.y(), w.position_m.x() - c.x());
      ASSERT_FALSE(env.Blocked(q_B, on_circle(arc)));
      // Which way the shadow lies: a step of 1 cm either way along the circle.
      const double dir = env.Blocked(q_B, on_circle(arc + 0.01)) ? 1.0 : -1.0;
      ASSERT_TRUE(env.Blocked(q_B, on_circle(arc + dir * 0.01))) << "no shadow within 1 cm of the result";
      double clear = 0.0, blocked = 0.01;  // along the circle from the result
      while (blocked - clear > 1e-12) {
        const double mid = 0.5 * (clear + blocked);
        (env.Blocked(q_B, on_circle(arc + dir * mid)) ? blocked : clear) = mid;
      }
      EXPECT_LE(clear, 2.0 * tol + 1e-9) << "tolerance " << tol << ", UAV at " << q_J.transpose();
    }
  }
}

}  // namespace
}  // namespace uavsec
