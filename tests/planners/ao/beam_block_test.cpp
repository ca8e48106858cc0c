#include "planners/ao/beam_block.hpp"

#include <chrono>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include <vector>

#include <gtest/gtest.h>

#include "models/plan.hpp"
#include "models/scenario.hpp"
#include "models/see_bound.hpp"
#include "planners/direct_path.hpp"
#include "tests/models/expect_bug.hpp"

namespace uavsec {
namespace {

constexpr int kK = 16;

// Column m of the K-point DFT (unit-modulus entries like an array response);
// distinct columns are orthogonal.
Eigen::VectorXcd DftColumn(int m) {
  Eigen::VectorXcd g(kK);
  for (int k = 0; k < kK; ++k) g(k) = std::polar(1.0, 2.0 * std::numbers::pi * m * k / kK);
  return g;
}

// A hand-made budget with unit noise, so SNR = signal and a = jam per gain.
BoundLinkBudget HandBudget(const Eigen::VectorXcd& g_u, const Eigen::VectorXcd& g_e, double snr_u, double snr_e,
                           double a_u, double a_e) {
  BoundLinkBudget b;
  b.g_user = g_u;
  b.g_eve = g_e;
  b.bs_signal_user_w = snr_u;
  b.bs_signal_eve_w = snr_e;
  b.jam_user_w_per_gain = a_u;
  b.jam_eve_w_per_gain = a_e;
  b.noise_user_w = 1.0;
  b.noise_eve_w = 1.0;
  return b;
}

// CSDP with tight tolerances: these tests pin the SDR itself (span-reduced
// and full), the reference the barrier solver is held to.
BeamBlockOptions TightOptions() {
  BeamBlockOptions o;
  o.solver = BeamBlockOptions::Solver::kCsdp;
  o.max_sca_iterations = 400;
  o.sca_tolerance = 0.0;  // until a step no longer gains
  o.sdp.objtol = 1e-9;
  return o;
}

TEST(BeamBlock, DefaultOptionsValidateAndBadOnesAreNamed) {
  EXPECT_NO_THROW(BeamBlockOptions{}.Validate());
  BeamBlockOptions bad;
  bad.max_sca_iterations = 0;
  bad.rank_one_tolerance = 2.0;
  bad.randomization_draws = -1;
  bad.sdp.objtol = -1.0;
  try {
    bad.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("BeamBlockOptions"), std::string::npos) << m;
    EXPECT_NE(m.find("max_sca_iterations = 0"), std::string::npos) << m;
    EXPECT_NE(m.find("rank_one_tolerance = 2"), std::string::npos) << m;
    EXPECT_NE(m.find("randomization_draws = -1"), std::string::npos) << m;
    EXPECT_NE(m.find("sdp.objtol = -1"), std::string::npos) << m;
  }
}

// g_u orthogonal to g_e, K = 16, unit noise. With w = alpha g_u/4 + beta g_e/4:
// x_u = 16 |alpha|^2, x_e = 16 |beta|^2, t = |alpha|^2 + |beta|^2. The user
// part log2((1 + snr_u + a_u x_u) / (1 + a_u x_u)) falls with x_u, so alpha = 0.
// With p = |beta|^2 and A = 16 a_e the eve part is
//   h(p) = log2(1 + A p) - log2(1 + snr_e + A p) - mu p,
//   h'(p) = (A / ln 2) snr_e / ((1 + A p)(1 + snr_e + A p)) - mu  (decreasing: h concave),
// so with v = 1 + A p the optimum solves v (v + snr_e) = A snr_e / (mu ln 2):
//   v = (-snr_e + sqrt(snr_e^2 + 4 A snr_e / (mu ln 2))) / 2.
struct OrthogonalCase {
  double snr_u = 1000.0, snr_e = 100.0, a_u = 50.0, a_e = 62.5, mu = 0.5, dt = 2.0;
  double A() const { return kK * a_e; }
  double Power() const {
    const double v = 0.5 * (-snr_e + std::sqrt(snr_e * snr_e + 4.0 * A() * snr_e / (mu * std::numbers::ln2)));
    return (v - 1.0) / A();
  }
  double Objective() const {
    const double p = Power();
    return dt * (std::log2(1.0 + snr_u) - std::log2(1.0 + snr_e / (1.0 + A() * p)) - mu * p);
  }
};

TEST(BeamBlock, OrthogonalDirectionsMatchStationarityCondition) {
  const OrthogonalCase c;
  const double p = c.Power();
  ASSERT_GT(p, 0.1);  // interior: 0.48848...
  ASSERT_LT(p, 0.9);
  const Eigen::VectorXcd g_u = DftColumn(0), g_e = DftColumn(3);
  const BoundLinkBudget b = HandBudget(g_u, g_e, c.snr_u, c.snr_e, c.a_u, c.a_e);
  for (const bool reduce : {true, false}) {
    BeamBlockOptions o = TightOptions();
    o.reduce_to_span = reduce;
    SlotBeamOptimizer opt(b, c.dt, 1, o);
    EXPECT_EQ(opt.sdp_dimension(), reduce ? 2 : kK);
    const SlotBeamResult r = opt.Improve(Eigen::VectorXcd::Zero(kK), c.mu, 1);
    ASSERT_TRUE(r.ok) << r.csdp_code;
    EXPECT_NEAR(r.objective, c.Objective(), 1e-9 * std::abs(c.Objective())) << "reduce " << reduce;
    // The optimum is flat (h''(p*) ~ -1.9 per unit p), so the objective pins
    // p only to ~sqrt(rounding): SCA stops when a step's gain is no longer
    // measurable (~4e-14 of 18.9), and its slow linear rate rho (~70 steps)
    // leaves |p - p*| ~ sqrt(2 * 4e-14 / (1.9 (1 - rho^2))) ~ 1e-6 of p. The
    // 32 x 32 relaxation (reduce = false) is solved less accurately by CSDP
    // than the 2 x 2 one.
    const double p_tol = (reduce ? 1e-5 : 1e-4) * p;
    EXPECT_NEAR(r.w.squaredNorm(), p, p_tol) << "reduce " << reduce;
    EXPECT_NEAR(std::norm(g_e.dot(r.w)), kK * p, kK * p_tol);
    EXPECT_LT(std::norm(g_u.dot(r.w)), 1e-6);  // a null toward the user
    EXPECT_GT(r.rank_one_exact, 0);
    std::printf("[ orthogonal ] reduce=%d p=%.12f expected %.12f, objective %.12f expected %.12f, %d SDP solves, %d SCA\n",
                reduce, r.w.squaredNorm(), p, r.objective, c.Objective(), r.sdp_solves, r.sca_iterations);
  }
}

TEST(BeamBlock, ZeroBeamWhenJammingCannotHelp) {
  const Eigen::VectorXcd g_u = DftColumn(0), g_e = DftColumn(5);
  const Eigen::VectorXcd start = 0.25 * g_e;  // |w|^2 = 1
  // (1) Jamming reaches the eve not at all (a_e = 0): power only hurts.
  {
    const BoundLinkBudget b = HandBudget(g_u, g_e, 1000.0, 10.0, 50.0, 0.0);
    SlotBeamOptimizer opt(b, 1.0, 1, BeamBlockOptions{});
    const SlotBeamResult r = opt.Improve(start, 0.01, 1);
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.w.squaredNorm(), 0.0);
    EXPECT_NEAR(r.objective, std::log2(1001.0) - std::log2(11.0), 1e-12);
  }
  // (2) Power priced far above what any jamming gains: h'(0) = A / ln 2 *
  // snr_e / (1 + snr_e) < 1000 * 16 / ln2 ~ 2.3e4 < mu.
  {
    const BoundLinkBudget b = HandBudget(g_u, g_e, 1000.0, 100.0, 50.0, 1000.0);
    SlotBeamOptimizer opt(b, 1.0, 1, BeamBlockOptions{});
    const SlotBeamResult r = opt.Improve(start, 1e5, 1);
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.w.squaredNorm(), 0.0);
    EXPECT_NEAR(r.objective, std::log2(1001.0) - std::log2(101.0), 1e-12);
  }
  // (3) The eve's channel is the user's (g_e = g_u) and the user's jamming
  // is stronger: r_u - r_e only falls with power, w = 0 wins.
  {
    const BoundLinkBudget b = HandBudget(g_u, g_u, 1000.0, 100.0, 100.0, 1.0);
    SlotBeamOptimizer opt(b, 1.0, 1, BeamBlockOptions{});
    EXPECT_EQ(opt.sdp_dimension(), 1);
    const SlotBeamResult r = opt.Improve(Eigen::VectorXcd::Zero(kK), 0.1, 1);
    ASSERT_TRUE(r.ok);
    EXPECT_EQ(r.w.squaredNorm(), 0.0);
  }
}

TEST(BeamBlock, ReducedAndFullDimensionAgreeOnPaperSlot) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  const Plan plan = DirectPathPlan(s);
  for (const int n : {10, 22}) {
    const BoundLinkBudget b = scorer.BoundBudget(plan.rows[n].q_m, plan.rows[n].phi_rad);
    const double mu = 0.02 * s.jammer.power_w;  // lambda = 0.02 bit/Hz/J
    double objective[2];
    for (const bool reduce : {true, false}) {
      BeamBlockOptions o = TightOptions();
      o.reduce_to_span = reduce;
      o.max_sca_iterations = 100;
      o.sca_tolerance = 1e-12;
      SlotBeamOptimizer opt(b, s.dt_s(), n, o);
      const SlotBeamResult r = opt.Improve(plan.rows[n].w, mu, 1);
      ASSERT_TRUE(r.ok) << r.csdp_code;
      EXPECT_LE(r.w.norm(), 1.0);
      objective[reduce ? 0 : 1] = r.objective;
    }
    EXPECT_NEAR(objective[0], objective[1], 1e-6 * std::abs(objective[0])) << "slot " << n;
  }
}

TEST(BeamBlock, PaperScenarioSeeRisesMonotonicallyFromZeroBeams) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  const Plan plan = DirectPathPlan(s);
  const double see0 = ScorePlanByBound(scorer, plan).see_bit_per_hz_per_j;
  EXPECT_EQ(see0, 0.0);  // straight path, no jamming: r_u < r_e,bound in every slot
  BeamBlockReport report;
  const auto t0 = std::chrono::steady_clock::now();
  const Plan out = OptimizeBeams(scorer, plan, BeamBlockOptions{}, &report);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(report.ok) << report.status;
  EXPECT_EQ(report.status, "ok");
  const double see1 = ScorePlanByBound(scorer, out).see_bit_per_hz_per_j;
  EXPECT_GT(see1, see0);
  EXPECT_EQ(see1, report.see_final_bit_per_hz_per_j);
  ASSERT_GE(report.see_history.size(), 2u);
  for (std::size_t i = 1; i < report.see_history.size(); ++i) {
    EXPECT_GE(report.see_history[i], report.see_history[i - 1]) << "iteration " << i;
  }
  EXPECT_LT(see1, 0.0503);  // the paper's ceiling, reached only with trajectory and angles too
  // Better than jamming the eve with MRT at full power (0.00164).
  EXPECT_GT(see1, 0.00164);
  for (int n = 1; n <= out.num_slots(); ++n) {
    EXPECT_LE(out.rows[n].w.norm(), 1.0) << "row " << n;
    EXPECT_EQ(out.rows[n].q_m, plan.rows[n].q_m);
    EXPECT_EQ(out.rows[n].phi_rad, plan.rows[n].phi_rad);
  }
  EXPECT_TRUE(FindPlanViolations(MakeWorld(s), out).empty()) << FormatViolations(FindPlanViolations(MakeWorld(s), out));
  std::printf("[ paper ] SEE %.6g -> %.6g bit/Hz/J in %.3f s: %d Dinkelbach, %d SCA, %d SDP solves, "
              "%d rank-one, %d randomized\n",
              see0, see1, seconds, report.dinkelbach_iterations, report.sca_iterations, report.sdp_solves,
              report.rank_one_exact, report.randomized);
}

TEST(BeamBlock, NeverLowersSeeOfAGoodStart) {
  // Start from the block's own output: a second pass may not lose anything.
  Scenario s = PaperScenario();
  s.mission.num_slots = 10;
  const SlotScorer scorer(MakeWorld(s));
  const Plan first = OptimizeBeams(scorer, DirectPathPlan(s), BeamBlockOptions{});
  const double see1 = ScorePlanByBound(scorer, first).see_bit_per_hz_per_j;
  const Plan second = OptimizeBeams(scorer, first, BeamBlockOptions{});
  EXPECT_GE(ScorePlanByBound(scorer, second).see_bit_per_hz_per_j, see1);
}

TEST(BeamBlock, SameSeedSameBeamsAlsoWhenRandomized) {
  Scenario s = PaperScenario();
  s.mission.num_slots = 8;
  const SlotScorer scorer(MakeWorld(s));
  const Plan plan = DirectPathPlan(s);
  BeamBlockOptions o;
  o.rank_one_tolerance = 0.0;  // every solve goes through Gaussian randomization
  o.max_dinkelbach_iterations = 3;
  BeamBlockReport ra, rb;
  const Plan a = OptimizeBeams(scorer, plan, o, &ra);
  const Plan b = OptimizeBeams(scorer, plan, o, &rb);
  EXPECT_GT(ra.randomized, 0);
  EXPECT_EQ(ra.sdp_solves, rb.sdp_solves);
  for (int n = 1; n <= s.mission.num_slots; ++n) EXPECT_EQ(a.rows[n].w, b.rows[n].w) << "row " << n;
  EXPECT_TRUE(FindPlanViolations(MakeWorld(s), a).empty());
}

TEST(BeamBlock, SdpFailureKeepsBeamsAndNamesSlotAndCode) {
  Scenario s = PaperScenario();
  s.mission.num_slots = 4;
  const SlotScorer scorer(MakeWorld(s));
  const Plan plan = DirectPathPlan(s);
  BeamBlockOptions o;
  o.solver = BeamBlockOptions::Solver::kCsdp;
  o.sdp.max_iterations = 1;  // CSDP stops with code 4 (maximum iterations)
  BeamBlockReport report;
  const Plan out = OptimizeBeams(scorer, plan, o, &report);
  EXPECT_FALSE(report.ok);
  EXPECT_NE(report.status.find("slot 1: CSDP returned 4"), std::string::npos) << report.status;
  for (int n = 1; n <= 4; ++n) EXPECT_EQ(out.rows[n].w, plan.rows[n].w);
}

TEST(BeamBlock, RejectsWrongShapes) {
  const Scenario s = PaperScenario();
  const SlotScorer scorer(MakeWorld(s));
  Plan plan = DirectPathPlan(s);
  plan.rows.pop_back();
  test_support::ExpectBug([&] { OptimizeBeams(scorer, plan, BeamBlockOptions{}); });  // a plan of N slots is the caller's duty
  const BoundLinkBudget b = HandBudget(DftColumn(0), DftColumn(1), 1, 1, 1, 1);
  SlotBeamOptimizer opt(b, 1.0, 1, BeamBlockOptions{});
  // The caller's bugs: logic_error (exit 1), not invalid_argument (bad input, exit 2).
  test_support::ExpectBug([&] { opt.Improve(Eigen::VectorXcd::Zero(3), 0.0, 1); });
  test_support::ExpectBug([&] { opt.Improve(Eigen::VectorXcd::Zero(kK), -1.0, 1); });
  test_support::ExpectBug([&] { SlotBeamOptimizer(b, 0.0, 1, BeamBlockOptions{}); });
}

}  // namespace
}  // namespace uavsec
