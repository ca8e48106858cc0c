#include "models/slot_scorer.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "models/channel.hpp"
#include "models/rotation.hpp"
#include "tests/models/expect_bug.hpp"

namespace uavsec {
namespace {

Eigen::VectorXcd RandomBeam(int k, unsigned seed, double norm = 1.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  Eigen::VectorXcd w(k);
  for (auto& x : w) x = {g(rng), g(rng)};
  return w * (norm / w.norm());
}

TEST(SlotScorerTest, MrtGainAtTheUserIsNbTimesPathGain) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  const Eigen::Vector3d d = s.user.position_m - s.base_station.position_m;
  const Eigen::Vector3d u = d.normalized();
  // |h_Bu^H w_B|^2 = beta_Bu |g^H w_B|^2 = N_B beta_Bu.
  EXPECT_NEAR(std::norm(scorer.bs_array().Gain(u.x(), u.y(), scorer.bs_beam().data())), 4.0, 1e-12);
  // Without jamming: r_u = log2(1 + P_B N_B beta0 d^-3.5 / sigma^2), d = |(100, 150, -12.5)| = 180.710 m.
  const SlotState slot = scorer.PrepareSlot({0, 0, 50}, Eigen::Vector3d::Zero(), Eigen::VectorXcd::Zero(16));
  const double dist = std::sqrt(100.0 * 100 + 150.0 * 150 + 12.5 * 12.5);
  const double snr = 100.0 * 4 * 7.259481705540117e-07 * std::pow(dist, -3.5) / 3.9810717055349695e-15;
  EXPECT_NEAR(scorer.UserRate_bps_per_hz(slot), std::log2(1 + snr), 1e-12);
}

TEST(SlotScorerTest, JammedUserRateMatchesExplicitChannelVectors) {
  // Second, independent computation: channel vectors h = sqrt(beta) g built
  // with Response() and the rotation of paper eqs. 1-4.
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  const Eigen::Vector3d q_J(20, 40, 50), phi(0.4, 0, -0.7);
  const Eigen::VectorXcd w = RandomBeam(16, 1, 0.8);
  const SlotState slot = scorer.PrepareSlot(q_J, phi, w);
  const Eigen::Vector3d u = DirectionInArray(ArrayOrientation(phi), q_J, s.user.position_m);
  const double beta_ju = PathGain(s.beta0(), (s.user.position_m - q_J).norm(), 2.8);
  const Eigen::VectorXcd h_ju = std::sqrt(beta_ju) * scorer.ma_array().Response(u.x(), u.y());
  const double beta_bu = PathGain(s.beta0(), (s.user.position_m - s.base_station.position_m).norm(), 3.5);
  const double gamma = 100.0 * 4 * beta_bu / (10.0 * std::norm(h_ju.dot(w)) + s.noise_user_w());
  EXPECT_NEAR(scorer.UserRate_bps_per_hz(slot), std::log2(1 + gamma), 1e-12 * std::log2(1 + gamma));
}

TEST(SlotScorerTest, BoundByHandWithoutJamming) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  const SlotState slot = scorer.PrepareSlot({0, 0, 50}, Eigen::Vector3d::Zero(), Eigen::VectorXcd::Zero(16));
  // rho_Be = |(150, 100)| = 180.278 m; dBe~ = sqrt(12.5^2 + (180.278 - 50)^2).
  const double d_be = std::hypot(12.5, std::hypot(150.0, 100.0) - 50.0);
  const Eigen::Vector3d u = (s.eve.nominal_position_m - s.base_station.position_m).normalized();
  const double array = std::norm(scorer.bs_array().Gain(u.x(), 0, scorer.bs_beam().data()));
  const double snr = 100.0 * s.beta0() * std::pow(d_be, -3.5) * array / s.noise_eve_w();
  EXPECT_NEAR(scorer.EveRateBound_bps_per_hz(slot), std::log2(1 + snr), 1e-12);
  EXPECT_GT(array, 0.0);
  EXPECT_LT(array, 4.0);  // the eve is off the MRT beam
}

TEST(SlotScorerTest, BoundEqualsPointRateWhenTheDiskIsAPoint) {
  Scenario s = PaperScenario();
  s.eve.radius_m = 0.0;
  const SlotScorer scorer(MakeWorld(s));
  for (unsigned seed = 0; seed < 5; ++seed) {
    const SlotState slot = scorer.PrepareSlot({10.0 * seed, 5, 50}, {0.2, 0, 0.1 * seed}, RandomBeam(16, seed));
    EXPECT_NEAR(scorer.EveRateBound_bps_per_hz(slot), scorer.EveRate_bps_per_hz(slot, 150, 100), 1e-12);
  }
}

TEST(SlotScorerTest, BoundBudgetReproducesBothRates) {
  // The planners' closed-form pieces must give back the scorer's own rates.
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  const Eigen::Vector3d q{40.0, 70.0, 50.0}, phi{0.4, 0.0, -0.7};
  const Eigen::VectorXcd w = RandomBeam(16, 7, 0.8);
  const BoundLinkBudget b = scorer.BoundBudget(q, phi);
  const SlotState slot = scorer.PrepareSlot(q, phi, w);
  const double g_u = std::norm(b.g_user.dot(w)), g_e = std::norm(b.g_eve.dot(w));  // dot() conjugates the left side
  const double gamma_u = b.bs_signal_user_w / (b.jam_user_w_per_gain * g_u + b.noise_user_w);
  const double gamma_e = b.bs_signal_eve_w / (b.jam_eve_w_per_gain * g_e + b.noise_eve_w);
  EXPECT_NEAR(std::log2(1 + gamma_u), scorer.UserRate_bps_per_hz(slot), 1e-12);
  EXPECT_NEAR(std::log2(1 + gamma_e), scorer.EveRateBound_bps_per_hz(slot), 1e-12);
  EXPECT_GT(g_u, 1e-3);  // a random beam: both terms matter
}

TEST(SlotScorerTest, SinrDerivativesMatchCentralDifferences) {
  // EveSinrWithDerivatives against EveSinr (the value) and central
  // differences (h = 1e-4 m) of log EveSinr (the gradient) and of the
  // analytic gradient (the Hessian), on random slots and points of the
  // paper's disk, for the paper's 4 x 4 panel and an 8 x 8 one. log(gamma)
  // varies on the scale of the worst-case grid step (>= 1.3 m here, from
  // the 1 rad phase rule), so its third derivatives are O(1 / m^3) to
  // within a factor of the jamming's dynamic range and the truncation error
  // h^2 / 6 f''' is ~1e-9 / m: 1e-6 of the derivatives' scale (1/m, 1/m^2)
  // holds with margin, and a wrong term errs by O(1).
  for (const int side : {4, 8}) {
    Scenario s = PaperScenario();
    s.jammer.nx = s.jammer.ny = side;
    const SlotScorer scorer(MakeWorld(s));
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    const double h = 1e-4;
    double worst_value = 0.0, worst_grad = 0.0, worst_hess = 0.0;
    for (int t = 0; t < 200; ++t) {
      const Eigen::Vector3d q(-100 + 400 * u(rng), -100 + 300 * u(rng), 50);
      const Eigen::Vector3d phi(std::numbers::pi * (u(rng) - 0.5), 0, std::numbers::pi * (u(rng) - 0.5));
      const SlotState slot = scorer.PrepareSlot(q, phi, RandomBeam(side * side, 100 + t, u(rng)));
      const double r = 50.0 * std::sqrt(u(rng)), a = 2 * std::numbers::pi * u(rng);
      const double x = 150.0 + r * std::cos(a), y = 100.0 + r * std::sin(a);
      const EveSinrJet j = scorer.EveSinrWithDerivatives(slot, x, y);
      const double sinr = scorer.EveSinr(slot, x, y);
      worst_value = std::max(worst_value, std::abs(j.sinr - sinr) / sinr);
      EXPECT_NEAR(j.log_sinr, std::log(sinr), 1e-12);
      auto f = [&](double dx, double dy) { return std::log(scorer.EveSinr(slot, x + dx, y + dy)); };
      const double gx = (f(h, 0) - f(-h, 0)) / (2 * h), gy = (f(0, h) - f(0, -h)) / (2 * h);
      worst_grad = std::max({worst_grad, std::abs(j.grad_x - gx), std::abs(j.grad_y - gy)});
      const EveSinrJet xp = scorer.EveSinrWithDerivatives(slot, x + h, y), xm = scorer.EveSinrWithDerivatives(slot, x - h, y),
                       yp = scorer.EveSinrWithDerivatives(slot, x, y + h), ym = scorer.EveSinrWithDerivatives(slot, x, y - h);
      worst_hess = std::max({worst_hess, std::abs(j.hess_xx - (xp.grad_x - xm.grad_x) / (2 * h)),
                             std::abs(j.hess_xy - (yp.grad_x - ym.grad_x) / (2 * h)),
                             std::abs(j.hess_xy - (xp.grad_y - xm.grad_y) / (2 * h)),
                             std::abs(j.hess_yy - (yp.grad_y - ym.grad_y) / (2 * h))});
    }
    EXPECT_LT(worst_value, 1e-12) << side;
    EXPECT_LT(worst_grad, 1e-6) << side;
    EXPECT_LT(worst_hess, 1e-6) << side;
  }
}

TEST(SlotScorerTest, SinrDerivativesInACityTakeThePointsLinkFactors) {
  // Behind the wall of ABlockedLinkTakesTheScenarioLoss (below) the UAV's
  // link is 20 dB down: the value is EveSinr's with the map, and since the
  // factor is constant around the point the derivatives are those of the
  // open-ground powers with the jamming scaled by 0.01.
  Scenario city = PaperScenario();
  city.environment.boxes.push_back({{90.0, 120.0}, {110.0, 125.0}, 40.0});
  const SlotScorer map(MakeWorld(city));
  Scenario scaled = PaperScenario();
  scaled.jammer.power_w *= 0.01;
  const SlotScorer open(MakeWorld(scaled));
  const Eigen::Vector3d q(100, 100, 50), phi(0.1, 0.0, 0.0);
  const Eigen::VectorXcd w = RandomBeam(16, 3);
  const SlotState m = map.PrepareSlot(q, phi, w), o = open.PrepareSlot(q, phi, w);
  const EveSinrJet a = map.EveSinrWithDerivatives(m, 100.0, 140.0), b = open.EveSinrWithDerivatives(o, 100.0, 140.0);
  EXPECT_NEAR(a.sinr, map.EveSinr(m, 100.0, 140.0), 1e-13 * a.sinr);
  EXPECT_NEAR(a.sinr, b.sinr, 1e-13 * a.sinr);
  for (auto [x, y] : {std::pair{a.grad_x, b.grad_x}, std::pair{a.grad_y, b.grad_y}, std::pair{a.hess_xx, b.hess_xx},
                      std::pair{a.hess_xy, b.hess_xy}, std::pair{a.hess_yy, b.hess_yy}}) {
    EXPECT_NEAR(x, y, 1e-12 * (std::abs(y) + 1e-3));
  }
  // At (100, 130) the wall blocks the BS's link too: both powers 20 dB down.
  Scenario both = scaled;
  both.base_station.power_w *= 0.01;
  const SlotScorer open_both(MakeWorld(both));
  const SlotState ob = open_both.PrepareSlot(q, phi, w);
  const EveSinrJet c = map.EveSinrWithDerivatives(m, 100.0, 130.0), d = open_both.EveSinrWithDerivatives(ob, 100.0, 130.0);
  EXPECT_NEAR(c.sinr, map.EveSinr(m, 100.0, 130.0), 1e-13 * c.sinr);
  EXPECT_NEAR(c.sinr, d.sinr, 1e-13 * c.sinr);
  EXPECT_NE(c.sinr, open.EveSinrWithDerivatives(o, 100.0, 130.0).sinr);  // the BS factor is applied
  for (auto [x, y] : {std::pair{c.grad_x, d.grad_x}, std::pair{c.grad_y, d.grad_y}, std::pair{c.hess_xx, d.hess_xx},
                      std::pair{c.hess_xy, d.hess_xy}, std::pair{c.hess_yy, d.hess_yy}}) {
    EXPECT_NEAR(x, y, 1e-12 * (std::abs(y) + 1e-3));
  }
}

TEST(SlotScorerTest, BeamOfWrongSizeIsRejected) {
  const SlotScorer scorer(MakeWorld(PaperScenario()));
  test_support::ExpectBug([&] { scorer.PrepareSlot({0, 0, 50}, Eigen::Vector3d::Zero(), Eigen::VectorXcd::Zero(4)); });
}

}  // namespace
}  // namespace uavsec

namespace uavsec {
namespace {

TEST(SlotScorerMapTest, ABuildingThatBlocksNothingChangesNoDigit) {
  // With no link blocked every factor is exactly 1, and x * 1.0 == x: the
  // scores are bit-identical to open ground.
  Scenario city = PaperScenario();
  city.environment.boxes.push_back({{900.0, 900.0}, {920.0, 920.0}, 30.0});
  const SlotScorer open(MakeWorld(PaperScenario())), map(MakeWorld(city));
  ASSERT_NE(map.environment(), nullptr);
  Eigen::VectorXcd w(16);
  for (int i = 0; i < 16; ++i) w(i) = std::polar(0.25, 0.7 * i);
  for (const Eigen::Vector3d& q : {Eigen::Vector3d(-100, 0, 50), Eigen::Vector3d(120, 60, 50)}) {
    const Eigen::Vector3d phi(0.3, 0.0, -0.2);
    const SlotState a = open.PrepareSlot(q, phi, w), b = map.PrepareSlot(q, phi, w);
    EXPECT_EQ(open.UserRate_bps_per_hz(a), map.UserRate_bps_per_hz(b));
    EXPECT_EQ(open.EveRateBound_bps_per_hz(a), map.EveRateBound_bps_per_hz(b));
    for (const double x : {110.0, 150.0, 190.0}) EXPECT_EQ(open.EveSinr(a, x, 100.0), map.EveSinr(b, x, 100.0));
    const BoundLinkBudget ba = open.BoundBudget(q, phi), bb = map.BoundBudget(q, phi);
    EXPECT_EQ(ba.bs_signal_user_w, bb.bs_signal_user_w);
    EXPECT_EQ(ba.bs_signal_eve_w, bb.bs_signal_eve_w);
    EXPECT_EQ(ba.jam_user_w_per_gain, bb.jam_user_w_per_gain);
    EXPECT_EQ(ba.jam_eve_w_per_gain, bb.jam_eve_w_per_gain);
  }
}

TEST(SlotScorerMapTest, ABlockedLinkTakesTheScenarioLoss) {
  // A 40 m wall between the UAV at (100, 100, 50) and the user at (100, 150):
  // the ray crosses y = 120..125 at z = 30..25 m. Nothing else is blocked.
  Scenario city = PaperScenario();
  city.environment.boxes.push_back({{90.0, 120.0}, {110.0, 125.0}, 40.0});
  const SlotScorer open(MakeWorld(PaperScenario())), map(MakeWorld(city));
  const Eigen::Vector3d q(100, 100, 50), phi(0.1, 0.0, 0.0);
  const SlotState s = map.PrepareSlot(q, phi, Eigen::VectorXcd::Zero(16));
  EXPECT_EQ(s.user_link_factor, 0.01);  // 20 dB, the default blocked_loss_db
  EXPECT_EQ(s.eve_nominal_link_factor, 1.0);
  const BoundLinkBudget ba = open.BoundBudget(q, phi), bb = map.BoundBudget(q, phi);
  EXPECT_DOUBLE_EQ(bb.jam_user_w_per_gain, 0.01 * ba.jam_user_w_per_gain);
  EXPECT_EQ(bb.jam_user_link_factor, 0.01);
  EXPECT_EQ(bb.jam_eve_w_per_gain, ba.jam_eve_w_per_gain);
  EXPECT_EQ(bb.bs_signal_user_w, ba.bs_signal_user_w);  // the BS -> user line passes west of the wall

  // The jamming an eve right behind the wall receives, by hand: 20 dB down.
  const SlotState o = open.PrepareSlot(q, phi, Eigen::VectorXcd::Constant(16, 0.25));
  const SlotState m = map.PrepareSlot(q, phi, Eigen::VectorXcd::Constant(16, 0.25));
  EXPECT_DOUBLE_EQ(map.JammingAt(m, 100.0, 140.0).power_w, 0.01 * open.JammingAt(o, 100.0, 140.0).power_w);
  EXPECT_EQ(map.JammingAt(m, 100.0, 60.0).power_w, open.JammingAt(o, 100.0, 60.0).power_w);

  // Per-metre loss instead: 10^(-0.5 L / 10) with L the occupied length.
  city.environment.loss_db_per_m = 0.5;
  const SlotScorer per_m(MakeWorld(city));
  const SlotState p = per_m.PrepareSlot(q, phi, Eigen::VectorXcd::Zero(16));
  const double length = per_m.environment()->OccupiedLength_m(q, city.user.position_m);
  // 5 m of wall crossed at 45 degrees: 7.07 m, to the voxel walk's resolution.
  EXPECT_GT(length, 5.0);
  EXPECT_LT(length, 9.0);
  EXPECT_DOUBLE_EQ(p.user_link_factor, std::pow(10.0, -0.5 * length / 10.0));
}

}  // namespace
}  // namespace uavsec
