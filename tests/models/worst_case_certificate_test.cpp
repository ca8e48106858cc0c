#include "models/worst_case_certificate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "models/environment.hpp"
#include "tests/models/eve_disk_helpers.hpp"

namespace uavsec {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::GridMax;
using testing::RandomBeam;

// A beam kind per trial: random, zero-forcing (null at the user, the rest
// toward the nominal eve: what the bound's beam block converges to), a
// random beam with a null forced at a random point of the disk, or none.
Eigen::VectorXcd TrialBeam(const SlotScorer& scorer, const Eigen::Vector3d& q, const Eigen::Vector3d& phi, int kind,
                           std::mt19937& rng) {
  const int k = scorer.ma_array().size();
  const Scenario& s = scorer.scenario();
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const BoundLinkBudget b = scorer.BoundBudget(q, phi);
  auto null_out = [](Eigen::VectorXcd w, const Eigen::VectorXcd& g) {
    return Eigen::VectorXcd(w - g * (g.dot(w) / g.squaredNorm()));
  };
  switch (kind) {
    case 0: return RandomBeam(k, rng);
    case 1: {
      const Eigen::VectorXcd w = null_out(b.g_eve, b.g_user);
      return w.norm() > 0 ? Eigen::VectorXcd(w / w.norm()) : RandomBeam(k, rng);
    }
    case 2: {
      const double r = s.eve.radius_m * std::sqrt(unit(rng)), a = 2 * kPi * unit(rng);
      const Eigen::Vector3d p(s.eve.nominal_position_m.x() + r * std::cos(a),
                              s.eve.nominal_position_m.y() + r * std::sin(a), 0.0);
      // The response toward p, as SlotScorer computes it (panel axes of phi).
      const SlotState probe = scorer.PrepareSlot(q, phi, Eigen::VectorXcd::Zero(k));
      const Eigen::Vector3d u = (p - q).normalized();
      const Eigen::VectorXcd g = scorer.ma_array().Response(probe.x_axis_W.dot(u), probe.y_axis_W.dot(u));
      const Eigen::VectorXcd w = null_out(RandomBeam(k, rng), g);
      return w / w.norm();
    }
    default: return Eigen::VectorXcd::Zero(k);
  }
}

TEST(WorstCaseCertificateTest, OptionsAreChecked) {
  CertificateOptions o;
  o.gap_bps_per_hz = 0.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = {};
  o.max_cells = 0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(WorstCaseCertificateTest, PointDiskIsCertifiedExactly) {
  Scenario s = PaperScenario();
  s.eve.radius_m = 0.0;
  const SlotScorer scorer(MakeWorld(s));
  std::mt19937 rng(3);
  const SlotState slot = scorer.PrepareSlot({50, 20, 50}, {0.3, 0, 0.2}, RandomBeam(16, rng));
  const CertifiedWorstCase c = WorstCaseCertifier(scorer).Certify(slot);
  EXPECT_TRUE(c.certified);
  EXPECT_EQ(c.upper_bound_bps_per_hz, scorer.EveRate_bps_per_hz(slot, 150, 100));
}

TEST(WorstCaseCertificateTest, WithoutJammingTheBoundIsTheBsSignalsMaximum) {
  // No beam: the rate is log2(1 + S / sigma^2), largest at the disk point
  // nearest the BS array's strongest direction; a fine grid lies below the
  // bound and within the gap plus the grid's own error of it.
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  const SlotState slot = scorer.PrepareSlot({0, 0, 50}, {0, 0, 0}, Eigen::VectorXcd::Zero(16));
  const CertifiedWorstCase c = WorstCaseCertifier(scorer).Certify(slot);
  ASSERT_TRUE(c.certified);
  const double grid = GridMax(scorer, slot, 0.25);
  EXPECT_GE(c.upper_bound_bps_per_hz, grid);
  EXPECT_LE(c.upper_bound_bps_per_hz - grid, 2e-3);
  EXPECT_LE(c.gap_bps_per_hz(), 1e-3);
}

// The acceptance's 1000 slots: 2x2 to 8x8 arrays, random UAV positions and
// panel angles, four kinds of beams. The certified bound must be at least
// the search's value and a dense grid's (both are attained rates, so any
// violation is a wrong "proof"), and, where the budget sufficed, within the
// gap of the best attained point (the search's, or the branch and bound's
// own where that is higher: then the search missed the maximum).
TEST(WorstCaseCertificateTest, AboveSearchAndGridAndWithinTheGapWhereCertified) {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int slots = 0, certified = 0, zero_kind = 0, zf = 0, zf_certified = 0, search_missed = 0;
  double worst_miss = 0.0;
  for (const int n : {2, 3, 4, 6, 8}) {
    Scenario s = PaperScenario();
    s.jammer.nx = s.jammer.ny = n;
    const SlotScorer scorer(MakeWorld(s));
    WorstCaseSearch search(scorer);
    const WorstCaseCertifier certifier(scorer);
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::Vector3d q(-100 + 400 * unit(rng), -50 + 250 * unit(rng), 50);
      const Eigen::Vector3d phi(kPi * (unit(rng) - 0.5), 0, kPi * (unit(rng) - 0.5));
      const int kind = trial % 4;
      const SlotState slot = scorer.PrepareSlot(q, phi, TrialBeam(scorer, q, phi, kind, rng));
      const WorstCaseResult found = search.Find(slot);
      const CertifiedWorstCase c = certifier.Certify(slot, &found);
      // The grid is the expensive part: a 1 m grid on every tenth slot.
      const double grid = trial % 10 == 0 ? GridMax(scorer, slot, 1.0) : 0.0;
      ++slots;
      zero_kind += kind == 2 && found.jamming_zeros > 0;
      EXPECT_GE(c.upper_bound_bps_per_hz, found.rate_bps_per_hz) << n << "x" << n << " trial " << trial;
      EXPECT_GE(c.upper_bound_bps_per_hz, grid) << n << "x" << n << " trial " << trial;
      EXPECT_GE(c.best_found_bps_per_hz, found.rate_bps_per_hz);  // it starts from the search's point
      EXPECT_LE(c.cells, CertificateOptions{}.max_cells);
      // The best point is attained: its rate is the scorer's there (the
      // search's value comes from the batched kernels: 1e-12 relative).
      const double attained =
          std::max(found.rate_bps_per_hz, scorer.EveRate_bps_per_hz(slot, c.best_position_m.x(), c.best_position_m.y()));
      EXPECT_NEAR(attained, c.best_found_bps_per_hz, 1e-12 * attained);
      if (c.certified) {
        ++certified;
        EXPECT_LE(c.gap_bps_per_hz(), 1e-3) << n << "x" << n << " trial " << trial;
      }
      if (c.best_found_bps_per_hz - found.rate_bps_per_hz > 1e-3) {
        ++search_missed;
        worst_miss = std::max(worst_miss, c.best_found_bps_per_hz - found.rate_bps_per_hz);
      }
      if (kind == 1) {
        ++zf;
        zf_certified += c.certified;
      }
    }
  }
  EXPECT_EQ(slots, 1000);
  // The beams with a forced null really put a zero of the jamming in the disk.
  EXPECT_GE(zero_kind, 200);
  // Random beams over a far UAV leave broad flat maxima that a first-order
  // bound closes slowly, so some slots exhaust the default budget (886 of
  // 1000 certified when written, 249 of the 250 zero-forcing ones). A guard
  // against the bound getting looser, not a property: a rounding change may
  // move a slot or two across the budget, not 36.
  EXPECT_GE(certified, 850);
  EXPECT_GE(zf_certified, zf - 5);
  RecordProperty("certified", certified);
  RecordProperty("search_missed_by_more_than_the_gap", search_missed);
  std::printf("certified %d of %d slots; the search missed the maximum by > 1e-3 in %d (at most %.4f bit/s/Hz)\n",
              certified, slots, search_missed, worst_miss);
}

TEST(WorstCaseCertificateTest, ABudgetTooSmallIsSaidAndStillABound) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  std::mt19937 rng(5);
  const Eigen::Vector3d q(150, 0, 50), phi(0.4, 0, 0.1);
  const SlotState slot = scorer.PrepareSlot(q, phi, TrialBeam(scorer, q, phi, 2, rng));
  CertificateOptions o;
  o.max_cells = 300;
  const CertifiedWorstCase c = WorstCaseCertifier(scorer, o).Certify(slot);
  EXPECT_FALSE(c.certified);
  EXPECT_GT(c.gap_bps_per_hz(), 1e-3);
  EXPECT_LE(c.cells, 300);
  WorstCaseSearch search(scorer);
  EXPECT_GE(c.upper_bound_bps_per_hz, search.Find(slot).rate_bps_per_hz);
}

TEST(WorstCaseCertificateTest, CityBoundAboveTheFineGrid) {
  // In urban.yaml the search misses maxima next to the 25 m block (issue 11);
  // the certificate bounds the map's factors per cell and so stays above a
  // fine grid there too.
  Scenario s = PaperScenario();
  s.environment.boxes = {{{105, 135}, {120, 160}, 25.0}, {{130, 35}, {190, 48}, 30.0}};
  const SlotScorer scorer(MakeWorld(s));
  WorstCaseSearch search(scorer);
  const WorstCaseCertifier certifier(scorer);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::Vector3d q(-100 + 400 * unit(rng), -20 + 60 * unit(rng), 50);
    const Eigen::Vector3d phi(kPi * (unit(rng) - 0.5), 0, kPi * (unit(rng) - 0.5));
    const SlotState slot = scorer.PrepareSlot(q, phi, TrialBeam(scorer, q, phi, trial % 3, rng));
    const WorstCaseResult found = search.Find(slot);
    const CertifiedWorstCase c = certifier.Certify(slot, &found);
    EXPECT_GE(c.upper_bound_bps_per_hz, found.rate_bps_per_hz);
    EXPECT_GE(c.upper_bound_bps_per_hz, GridMax(scorer, slot, 0.5)) << "trial " << trial;
  }
}

TEST(EnvironmentHullTest, ClearOnlyWhenNoBuildingMeetsTheHull) {
  EnvironmentParams p;
  p.boxes = {{{10, -5}, {20, 5}, 30.0}};
  const Environment env(p);
  const Eigen::Vector3d uav(0, 0, 50);
  // Behind the tower, seen from the UAV: blocked for some of the cell.
  EXPECT_FALSE(env.HullClear(uav, {30, -2}, {32, 2}));
  // Beside it: every ray passes south of the tower.
  EXPECT_TRUE(env.HullClear(uav, {0, -40}, {4, -30}));
  // Above it is no help when the cell is far behind, but a high apex over a
  // near cell sees past the roof.
  EXPECT_TRUE(env.HullClear({15, 0, 100}, {-10, -2}, {-8, 2}) == !env.Blocked({15, 0, 100}, {-8, 0, 0}) ||
              !env.HullClear({15, 0, 100}, {-10, -2}, {-8, 2}));
  // Consistency with the rays: a clear hull means every sampled link is clear.
  for (double x = -10; x <= 60; x += 7) {
    for (double y = -30; y <= 30; y += 7) {
      if (!env.HullClear(uav, {x, y}, {x + 3, y + 3})) continue;
      for (double a = 0; a <= 3; a += 0.5) {
        for (double b = 0; b <= 3; b += 0.5) EXPECT_FALSE(env.Blocked(uav, {x + a, y + b, 0})) << x << " " << y;
      }
    }
  }
}

}  // namespace
}  // namespace uavsec
