// Over 500 lines: one study tool (relaxation, its grid and the two-point
// variant, and its report) that is run alone, not a library unit.
// An upper bound of the worst-case SEE that ANY plan can reach on a
// scenario, by a relaxation solved globally over the path (docs/results.md,
// "How far from the best robust plan"). Not a test: a study tool, ~2 s on
// the paper scenario at the default 4 m grid (--two-point: 96 s at 8 m,
// 263 s at 5 m, one core).
//   ./build/bench/uavsec_robust_relaxation SCENARIO.yaml [grid m, default 4] [PATH_PLAN.csv] [--two-point]
//   ./build/bench/uavsec_robust_relaxation SCENARIO.yaml GRID_M --check PLAN.csv [--two-point]
//   ./build/bench/uavsec_robust_relaxation SCENARIO.yaml GRID_M --probe N --two-point
//
// The relaxation, each step giving away something a real plan must pay:
//  - the eve stands at ONE point p of the disk (any point's rate is at
//    most the disk's maximum); each cell tries a few points and keeps the
//    lowest reward, each being a bound;
//  - the beam's gains toward p and the user are bounded by their two
//    directions alone, whatever the panel's angles: with
//    c = |g_u^H w| / (sqrt(K) |w|) the share of the beam toward the user,
//    |g_p^H w|^2 <= K |w|^2 G(c), G(c) = cos^2(max(0, arccos c - arccos rho)),
//    where rho <= |g_u^H g_p| / K bounds the two responses' correlation
//    from below over every orientation (below): a beam that spares the
//    user cannot fully reach an eve seen in nearly the same direction.
//    With rho = 0 (directions far apart, or a map, whose blockage could
//    spare the user) G = 1: the full array gain toward p, the user unjammed;
//  - jamming at p by the map's factor 1 (blockage only lowers it), the user
//    jammed as from the cell's point farthest from it, the rotation energy
//    dropped (>= 0); transmission costs P_J |w|^2 dt;
//  - keep-outs ignored (more paths, a larger maximum).
// The correlation bound: the element phases are pi (a u_x + b u_y), with
// (u_x, u_y) a direction's components on the panel's axes, so
// |g_u^H g_p| / K = |D_nx(pi dx)| |D_ny(pi dy)|, D_N(t) = sin(N t / 2) /
// (N sin(t / 2)), where |dx|, |dy| <= |d_u - d_p| = 2 sin(theta / 2) in any
// orientation (theta: the angle between the two directions) and |D_N|
// falls on [0, 2 pi / N]. theta is taken at its largest over the cell: the
// centre's angle plus asin(r / distance) for each end, r the cell's radius
// with the altitude tolerance.
// Per slot and cell the reward is the largest, over |w|^2 = t in [0, 1]
// and c in [0, rho] (c > rho only jams the user more), of
//   dt [r_u(user jamming ~ c^2 t) - r_e(jamming at p ~ G(c) t)]^+ - lambda P_J t dt,
// by branch and bound over (c, t) boxes, each bounded by its corners (r_u
// falls with c and t, G rises with c), so the value returned bounds the
// maximum from above (within 1e-4 bit/Hz of it, or after 4000 boxes: a
// bound either way); with rho = 0 it
// has a closed form (the bracket is concave in t). The distances are each
// cell's nearest to p and farthest from the user, so the cell's value
// bounds every position in it.
// Paths: dynamic programming over the cells of a grid at the altitude,
// a step between cells c, c' allowed if |c - c'| <= V_max dt + h sqrt(2)
// and priced at the least propulsion power over the step lengths
// |c - c'| +- h sqrt(2) (P(v) is checked unimodal, so that minimum is exact).
// Every real path lies in some cell sequence that the DP prices no higher,
// so with F(lambda) the DP's maximum of secrecy - lambda * energy,
// F(lambda) <= 0 proves SEE <= lambda for every plan; bisection on lambda.
//
// With --check PLAN.csv, checks the relaxation's promise slot by slot on a
// real plan instead (the test's evidence that the slack is right).
//
// With PATH_PLAN.csv, also writes the best path of the same relaxation with
// true step lengths (no cell slack, speed limit exact) as a plan (zero
// beams, initial angles): a start for `--option init=` that is global over
// paths rather than local.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/plan.hpp"
#include "models/propulsion.hpp"
#include "models/rotation.hpp"
#include "models/slot_scorer.hpp"
#include "models/worst_case.hpp"
#include "sim/io/map_io.hpp"
#include "sim/io/plan_csv.hpp"
#include "sim/io/scenario_yaml.hpp"

namespace {

using namespace uavsec;

constexpr double kMinusInf = -std::numeric_limits<double>::infinity();
// What a valid plan may exceed its limits by (PlanTolerances' defaults):
// the bound covers those plans too.
const PlanTolerances kTolerances{};
const double kStepTolerance_m = kTolerances.position_m;               // step length, and altitude
const double kRhoMax = (1.0 + kTolerances.beam_norm) * (1.0 + kTolerances.beam_norm);  // |w|^2

struct Grid {
  double x0, y0, h;
  int nx, ny;
  double X(int i) const { return x0 + i * h; }
  double Y(int j) const { return y0 + j * h; }
};

struct Step {
  int di, dj;
  double power_w;  // the least propulsion power over the step's possible lengths
};

class Relaxation {
 public:
  // two_point: the user's direction enters the beam's gain (header); else
  // the full array gain toward the eve's point, the user unjammed.
  Relaxation(const World& world, double h, bool two_point)
      : scorer_(world), s_(scorer_.scenario()), two_point_(two_point) {
    const Scenario& s = s_;
    const MissionParams& m = s.mission;
    dt_ = s.dt_s();
    const double reach = m.max_speed_mps * m.flight_time_s;
    // Cells every real path can visit: within reach of both ends (and a
    // margin), with q_I on a cell centre; q_F must be one too (checked).
    grid_.h = h;
    const double lo_x = std::min(m.start_m.x(), m.end_m.x()) - reach / 2 - h;
    const double hi_x = std::max(m.start_m.x(), m.end_m.x()) + reach / 2 + h;
    const double lo_y = std::min(m.start_m.y(), m.end_m.y()) - reach / 2 - h;
    const double hi_y = std::max(m.start_m.y(), m.end_m.y()) + reach / 2 + h;
    grid_.x0 = m.start_m.x() - std::ceil((m.start_m.x() - lo_x) / h) * h;
    grid_.y0 = m.start_m.y() - std::ceil((m.start_m.y() - lo_y) / h) * h;
    grid_.nx = static_cast<int>(std::ceil((hi_x - grid_.x0) / h)) + 1;
    grid_.ny = static_cast<int>(std::ceil((hi_y - grid_.y0) / h)) + 1;
    start_ = Cell(m.start_m.x(), m.start_m.y());
    // q_F's cell: its centre need not be q_F for the bound (the cell slack
    // covers it), only for the path BestPath writes.
    end_ = Cell(m.end_m.x(), m.end_m.y());
    end_on_centre_ = std::abs(grid_.X(end_ / grid_.ny) - m.end_m.x()) <= 1e-9 &&
                     std::abs(grid_.Y(end_ % grid_.ny) - m.end_m.y()) <= 1e-9;
    CheckUnimodal();
    BuildCells();
  }

  // The bound: the least lambda found with F(lambda) <= 0, to 1e-7
  // relative; `hi` a first guess (any lambda; a known bound saves steps).
  double UpperBound(double hi = 1.0) const {
    double at_hi = F(hi, true, nullptr);
    while (at_hi > 0.0) hi *= 2.0, at_hi = F(hi, true, nullptr);
    if (at_hi == kMinusInf) throw std::runtime_error("no cell path reaches q_F: the grid is too coarse");
    double lo = 0.9 * hi;
    if (F(lo, true, nullptr) <= 0.0) lo = 0.0;
    while (hi - lo > 1e-7 * hi) {
      const double mid = 0.5 * (lo + hi);
      (F(mid, true, nullptr) > 0.0 ? lo : hi) = mid;
    }
    return hi;
  }

  // The best path of the relaxation with exact step lengths, at lambda.
  Plan BestPath(double lambda) const {
    if (!end_on_centre_) throw std::invalid_argument("for the path, q_F - q_I must be a multiple of the grid step in x and y");
    std::vector<int> cells;
    F(lambda, false, &cells);
    const int N = s_.mission.num_slots;
    Plan plan;
    plan.rows.resize(N + 1);
    for (int n = 0; n <= N; ++n) {
      PlanRow& r = plan.rows[n];
      r.t_s = n * dt_;
      r.q_m = {grid_.X(cells[n] / grid_.ny), grid_.Y(cells[n] % grid_.ny), s_.mission.altitude_m};
      r.phi_rad = s_.initial_angles_rad;
      r.w = Eigen::VectorXcd::Zero(s_.num_ma_elements());
    }
    plan.rows.front().q_m = s_.mission.start_m;
    plan.rows.back().q_m = s_.mission.end_m;
    return plan;
  }

  // The relaxation's promise on one real plan, slot by slot, at lambda = the
  // plan's own worst-case SEE (by the search): each slot's reward is at
  // least the plan's dt [r_u - r_e]^+ - lambda P_J |w|^2 dt, and each step
  // is one the DP allows, priced at most at the plan's propulsion. Then the
  // plan's cell path has a DP value >= secrecy - lambda E >= 0, as the bound
  // needs. Returns the failures (empty: all hold), one line each.
  std::vector<std::string> Check(const Plan& plan) const {
    const int N = s_.mission.num_slots;
    WorstCaseSearch search(scorer_);
    std::vector<double> secrecy(N + 1, 0.0), transmit(N + 1, 0.0), propulsion(N + 1, 0.0);
    double total_secrecy = 0.0, total_energy = 0.0;
    for (int n = 1; n <= N; ++n) {
      const PlanRow& r = plan.rows[n];
      const SlotState st = scorer_.PrepareSlot(r.q_m, r.phi_rad, r.w);
      secrecy[n] = dt_ * std::max(0.0, scorer_.UserRate_bps_per_hz(st) - search.Find(st).rate_bps_per_hz);
      transmit[n] = s_.jammer.power_w * r.w.squaredNorm() * dt_;
      propulsion[n] = PropulsionPower_w(s_.propulsion, (r.q_m - plan.rows[n - 1].q_m).norm() / dt_) * dt_;
      total_secrecy += secrecy[n];
      total_energy += transmit[n] + propulsion[n];
    }
    const double lambda = total_secrecy / total_energy;  // >= the SEE with the rotation energy
    std::vector<std::string> bad;
    const double pad = grid_.h * std::sqrt(2.0) + kStepTolerance_m;
    for (int n = 1; n <= N; ++n) {
      const PlanRow& r = plan.rows[n];
      const int c = Cell(r.q_m.x(), r.q_m.y()), b = Cell(plan.rows[n - 1].q_m.x(), plan.rows[n - 1].q_m.y());
      const double reward = Reward(c, lambda), real = secrecy[n] - lambda * transmit[n];
      if (reward < real - 1e-12) bad.push_back("slot " + std::to_string(n) + ": reward " + std::to_string(reward) + " < " + std::to_string(real));
      const double d = grid_.h * std::hypot(c / grid_.ny - b / grid_.ny, c % grid_.ny - b % grid_.ny);
      if (d > s_.mission.max_speed_mps * dt_ + pad + 1e-12) bad.push_back("step " + std::to_string(n) + ": not allowed");
      if (LeastPower(d - pad, d + pad) * dt_ > propulsion[n] + 1e-9) bad.push_back("step " + std::to_string(n) + ": priced above its propulsion");
    }
    return bad;
  }

  // The two-point reward against the beams that push it hardest: at
  // `samples` random positions (within a cell of the cell's centre, the
  // altitude within its tolerance; half of them within 60 m of q_F, where
  // the user and the eve line up), random panel angles, and the beam
  // family that is optimal for the two-point problem (a share c toward the
  // user, the rest on the eve candidate's component orthogonal to it, in
  // phase), at its best c and |w|^2: the slot's value with the eve at a
  // candidate point must not exceed that candidate's reward.
  // Returns the failures.
  std::vector<std::string> Probe(int samples, double lambda) const {
    std::vector<std::string> bad;
    double worst_margin = std::numeric_limits<double>::infinity();
    std::uint64_t state = 0x9E3779B97F4A7C15ull;
    auto uniform = [&state] {  // splitmix64: reproducible, no <random> distribution differences
      state += 0x9E3779B97F4A7C15ull;
      std::uint64_t z = state;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
    };
    const MissionParams& m = s_.mission;
    const int K = s_.num_ma_elements();
    const double pj = s_.jammer.power_w;
    for (int k = 0; k < samples; ++k) {
      Eigen::Vector3d q;
      if (k % 2 == 0) {
        q = m.end_m + Eigen::Vector3d(120 * uniform() - 60, 120 * uniform() - 60, 0.0);
      } else {
        q = Eigen::Vector3d(grid_.X(0) + uniform() * (grid_.nx - 1) * grid_.h, grid_.Y(0) + uniform() * (grid_.ny - 1) * grid_.h, m.altitude_m);
      }
      q.z() = m.altitude_m + (2 * uniform() - 1) * kStepTolerance_m;
      const int cell = Cell(q.x(), q.y());
      const Eigen::Vector3d phi(M_PI * (2 * uniform() - 1), M_PI * (2 * uniform() - 1), M_PI * (2 * uniform() - 1));
      const Eigen::Matrix3d R = ArrayOrientation(phi);
      auto response = [&](const Eigen::Vector3d& target) {
        const Eigen::Vector3d u = (target - q).normalized();
        return Eigen::VectorXcd(scorer_.ma_array().Response(R.col(0).dot(u), R.col(1).dot(u)) / std::sqrt(K));
      };
      const CellTerms& ct = terms_[cell];
      const Candidate& p = ct.p[k % kCandidates];
      const Eigen::VectorXcd gu = response(s_.user.position_m), gp = response(Eigen::Vector3d(p.x, p.y, 0.0));
      const std::complex<double> corr = gu.dot(gp);  // gu^H gp
      Eigen::VectorXcd v = gp - corr * gu;
      // The family's best (c, |w|^2) on a 40 x 40 grid: the value the reward must cover.
      double best = kMinusInf, best_c = 0.0, best_t = 0.0;
      for (int ic = 0; ic < 40; ++ic) {
        for (int it = 1; it <= 40; ++it) {
          const double c = ic / 39.0, t = kRhoMax * it / 40.0;
          const std::complex<double> phase = std::abs(corr) > 0 ? corr / std::abs(corr) : 1.0;
          Eigen::VectorXcd w = c * phase * gu;
          if (v.norm() > 0) w += std::sqrt(std::max(0.0, 1 - c * c)) * v.normalized();
          w *= std::sqrt(t);
          const SlotState st = scorer_.PrepareSlot(q, phi, w);
          const double re = scorer_.EveRate_bps_per_hz(st, p.x, p.y);
          const double value = dt_ * std::max(0.0, scorer_.UserRate_bps_per_hz(st) - re) - lambda * pj * t * dt_;
          if (value > best) best = value, best_c = c, best_t = t;
        }
      }
      const double reward = RewardTwoPoint(p, ct.a_user_w, lambda);
      if (reward < best - 1e-9) {
        char line[200];
        std::snprintf(line, sizeof line, "probe %d at (%.2f, %.2f, %.2f), c %.4f, |w|^2 %.4f: reward %.6f < %.6f", k, q.x(), q.y(), q.z(), best_c, best_t, reward, best);
        bad.push_back(line);
      }
      worst_margin = std::min(worst_margin, reward - best);
    }
    std::printf("least margin reward - value: %.3g bit/Hz\n", worst_margin);
    return bad;
  }

 private:
  int Cell(double x, double y) const {
    const int i = static_cast<int>(std::lround((x - grid_.x0) / grid_.h));
    const int j = static_cast<int>(std::lround((y - grid_.y0) / grid_.h));
    return i * grid_.ny + j;
  }

  void CheckUnimodal() {
    // P(v) on [0, V_max] at 1e-4 m/s: non-increasing, then non-decreasing.
    const double vmax = s_.mission.max_speed_mps;
    double prev = PropulsionPower_w(s_.propulsion, 0.0);
    bool rising = false;
    v_min_ = 0.0;
    double p_min = prev;
    for (int i = 1; i <= 150000; ++i) {
      const double v = vmax * i / 150000.0;
      const double p = PropulsionPower_w(s_.propulsion, v);
      if (p < p_min) p_min = p, v_min_ = v;
      if (p > prev) rising = true;
      if (rising && p < prev - 1e-9) throw std::runtime_error("P(v) is not unimodal on [0, V_max]");
      prev = p;
    }
  }
  double LeastPower(double lo_m, double hi_m) const {
    const double lo = std::max(0.0, lo_m) / dt_, hi = std::min(s_.mission.max_speed_mps + kStepTolerance_m / dt_, hi_m / dt_);
    // v_min_ is the minimizer on a 1e-4 m/s grid: P there exceeds the true
    // minimum by far less than the 1e-6 W taken off.
    return PropulsionPower_w(s_.propulsion, std::clamp(v_min_, lo, std::max(lo, hi))) - 1e-6;
  }

  // One disk point a cell's reward may assume the eve at.
  struct Candidate {
    double signal_w{0.0};  // the BS's signal there
    double a_w{0.0};       // P_J beta0 K d^-alpha at the cell's point nearest to it
    double rho{0.0};       // lower bound of |g_u^H g_p| / K over the cell and every orientation
    double x{0.0}, y{0.0};  // where it is (for Probe)
  };
  static constexpr int kCandidates = 2;
  struct CellTerms {
    double a_user_w{0.0};  // P_J beta0 K d^-alpha at the cell's point farthest from the user
    Candidate p[kCandidates];
  };

  // |D_N(t)| lower bound on [0, t]: D_N falls on [0, 2 pi / N], so its value
  // at t bounds it there; beyond, 0. The 1e-12 covers rounding.
  static double DirichletFloor(int N, double t) {
    if (N == 1 || t <= 0.0) return 1.0;
    if (t >= 2.0 * M_PI / N) return 0.0;
    return std::max(0.0, std::sin(N * t / 2) / (N * std::sin(t / 2)) - 1e-12);
  }

  void BuildCells() {
    // The altitude may be off by the plan tolerance: the lower, the more jamming.
    const double h = grid_.h, alt = s_.mission.altitude_m - kStepTolerance_m;
    const double alt_hi = s_.mission.altitude_m + kStepTolerance_m;
    const Eigen::Vector3d& c = s_.eve.nominal_position_m;
    const Eigen::Vector3d& q_u = s_.user.position_m;
    const double eps = s_.eve.radius_m;
    // Disk points at 1 m (any point gives a valid bound; a denser set only a tighter one).
    struct DiskPoint {
      double x, y, signal_w;
    };
    std::vector<DiskPoint> disk, rim;
    for (double dx = -eps; dx <= eps; dx += 1.0) {
      for (double dy = -eps; dy <= eps; dy += 1.0) {
        if (dx * dx + dy * dy <= eps * eps) disk.push_back({c.x() + dx, c.y() + dy, scorer_.EveSignal_w(c.x() + dx, c.y() + dy)});
      }
    }
    for (int k = 0; k < 360; ++k) {  // the rim at 1 degree: where an eve is nearest in angle to the user
      const double x = c.x() + eps * std::cos(k * M_PI / 180), y = c.y() + eps * std::sin(k * M_PI / 180);
      rim.push_back({x, y, scorer_.EveSignal_w(x, y)});
    }
    const double alpha = s_.path_loss.jammer_eve, alpha_u = s_.path_loss.jammer_user;
    const double gain = s_.jammer.power_w * s_.beta0() * s_.num_ma_elements();
    const int K = s_.num_ma_elements();
    const SlotState st = scorer_.PrepareSlot(s_.mission.start_m, s_.initial_angles_rad,
                                             Eigen::VectorXcd::Zero(K));
    ru0_ = scorer_.UserRate_bps_per_hz(st);  // the BS -> user link does not depend on the UAV
    const BoundLinkBudget b = scorer_.BoundBudget(s_.mission.start_m, s_.initial_angles_rad);
    user_signal_w_ = b.bs_signal_user_w;
    noise_user_w_ = b.noise_user_w;
    // A map may block the UAV -> user link: then nothing bounds the user's jamming from below.
    const bool two_point = two_point_ && s_.environment.empty();
    // The cell's radius with the altitude tolerance: how far a position in it is from the centre.
    const double r = std::sqrt(h * h / 2 + kStepTolerance_m * kStepTolerance_m);
    auto angle_max = [&](const Eigen::Vector3d& o, double px, double py) {
      const Eigen::Vector3d to_u = q_u - o, to_p = Eigen::Vector3d(px, py, 0.0) - o;
      const double du = to_u.norm(), dp = to_p.norm();
      if (r >= du || r >= dp) return M_PI;
      const double theta = std::acos(std::clamp(to_u.dot(to_p) / (du * dp), -1.0, 1.0));
      return std::min(M_PI, theta + std::asin(r / du) + std::asin(r / dp) + 1e-12);
    };
    auto rho_floor = [&](double theta) {
      const double t = M_PI * 2.0 * std::sin(theta / 2);  // pi |d_u - d_p|
      return DirichletFloor(s_.jammer.nx, t) * DirichletFloor(s_.jammer.ny, t);
    };
    auto a_at = [&](double x, double y, const DiskPoint& p) {
      const double nx = std::clamp(p.x, x - h / 2, x + h / 2), ny = std::clamp(p.y, y - h / 2, y + h / 2);
      const double d2 = (nx - p.x) * (nx - p.x) + (ny - p.y) * (ny - p.y) + alt * alt;
      return gain * std::pow(d2, -alpha / 2);
    };
    const int cells = grid_.nx * grid_.ny;
    terms_.resize(cells);
    for (int i = 0; i < grid_.nx; ++i) {
      for (int j = 0; j < grid_.ny; ++j) {
        const double x = grid_.X(i), y = grid_.Y(j);
        const Eigen::Vector3d o(x, y, s_.mission.altitude_m);
        CellTerms& ct = terms_[i * grid_.ny + j];
        // The user's jamming at its least: from the cell's farthest corner.
        const double fx = std::max(std::abs(q_u.x() - (x - h / 2)), std::abs(q_u.x() - (x + h / 2)));
        const double fy = std::max(std::abs(q_u.y() - (y - h / 2)), std::abs(q_u.y() - (y + h / 2)));
        ct.a_user_w = gain * std::pow(fx * fx + fy * fy + (alt_hi - q_u.z()) * (alt_hi - q_u.z()), -alpha_u / 2);
        // Candidate 0: the point hardest to jam by the ratio S_p d^alpha.
        double best = kMinusInf;
        const DiskPoint* star = nullptr;
        for (const DiskPoint& p : disk) {
          const double d2 = (x - p.x) * (x - p.x) + (y - p.y) * (y - p.y) + alt * alt;
          const double score = std::log(p.signal_w) + 0.5 * alpha * std::log(d2);
          if (score > best) best = score, star = &p;
        }
        ct.p[0] = {star->signal_w, a_at(x, y, *star), two_point ? rho_floor(angle_max(o, star->x, star->y)) : 0.0, star->x, star->y};
        // Candidate 1: the rim point whose eve keeps the highest rate when the beam spares the user
        // (c = 0, |w| = 1: jamming a (1 - rho^2)), a guess; any point is a bound.
        ct.p[1] = ct.p[0];
        if (two_point) {
          double worst = kMinusInf;
          for (const DiskPoint& p : rim) {
            const double rho = rho_floor(angle_max(o, p.x, p.y));
            if (rho <= 0.0) continue;
            const double a = a_at(x, y, p);
            const double score = p.signal_w / (a * (1.0 - rho * rho) + scorer_.noise_eve_w());
            if (score > worst) worst = score, ct.p[1] = {p.signal_w, a, rho, p.x, p.y};
          }
        }
      }
    }
  }

  double UserRate(double jamming_w) const { return std::log2(1.0 + user_signal_w_ / (jamming_w + noise_user_w_)); }
  double EveRate(const Candidate& p, double jamming_w) const {
    return std::log2(1.0 + p.signal_w / (jamming_w + scorer_.noise_eve_w()));
  }

  // max over t in [0, 1] of dt [r_u(0) - r_e(a t)]^+ - lambda P_J t dt: the
  // bracket is concave in t, its stationary point in closed form.
  double RewardFullGain(const Candidate& p, double a, double lambda) const {
    const double S = p.signal_w, sigma = scorer_.noise_eve_w(), pj = s_.jammer.power_w;
    const double x = 0.5 * (-S + std::sqrt(S * S + 4.0 * S * a / (std::log(2.0) * lambda * pj)));
    const double t = std::clamp((x - sigma) / a, 0.0, kRhoMax);
    const double f = dt_ * (ru0_ - EveRate(p, a * t)) - lambda * pj * t * dt_;
    return std::max(f, 0.0);
  }

  // The reward with the eve at p (header): branch and bound over (c, t).
  double RewardTwoPoint(const Candidate& p, double a_user, double lambda) const {
    const double rho = p.rho, pj = s_.jammer.power_w;
    if (rho <= 0.0) return RewardFullGain(p, p.a_w, lambda);
    const double rho_c = std::sqrt(std::max(0.0, 1.0 - rho * rho));
    auto G = [&](double c) {
      if (c >= rho) return 1.0;
      const double v = rho * c + rho_c * std::sqrt(std::max(0.0, 1.0 - c * c));
      return std::min(1.0, v * v);
    };
    // f with the user jammed by ju, the eve by je, |w|^2 = t.
    auto f = [&](double ju, double je, double t) {
      return dt_ * std::max(0.0, UserRate(ju) - EveRate(p, je)) - lambda * pj * t * dt_;
    };
    struct Box {
      double c0, c1, t0, t1, upper;
      int depth;
      bool operator<(const Box& o) const { return upper < o.upper; }
    };
    auto upper = [&](double c0, double c1, double t0, double t1) {
      return f(a_user * c0 * c0 * t0, p.a_w * G(c1) * t1, t0);
    };
    auto point = [&](double c, double t) { return f(a_user * c * c * t, p.a_w * G(c) * t, t); };
    // A value f takes: the beam sparing the user exactly (c = 0).
    double lower = RewardFullGain(p, p.a_w * G(0.0), lambda);
    std::priority_queue<Box> open;
    open.push({0.0, rho, 0.0, kRhoMax, upper(0.0, rho, 0.0, kRhoMax), 0});
    constexpr double kTol = 1e-4;
    int pops = 0;
    for (; pops < 4000; ++pops) {
      const Box top = open.top();
      if (top.upper <= lower + kTol) break;
      open.pop();
      Box a = top, b = top;
      if (top.depth % 2 == 0) {
        a.c1 = b.c0 = 0.5 * (top.c0 + top.c1);
      } else {
        a.t1 = b.t0 = 0.5 * (top.t0 + top.t1);
      }
      for (Box* x : {&a, &b}) {
        x->depth = top.depth + 1;
        x->upper = std::min(top.upper, upper(x->c0, x->c1, x->t0, x->t1));
        lower = std::max(lower, point(0.5 * (x->c0 + x->c1), 0.5 * (x->t0 + x->t1)));
        open.push(*x);
      }
    }
    return std::max(0.0, open.top().upper);
  }

  // The least of the candidates' rewards: each bounds the slot's value.
  double Reward(int cell, double lambda) const {
    const CellTerms& ct = terms_[cell];
    double r = RewardTwoPoint(ct.p[0], ct.a_user_w, lambda);
    for (int k = 1; k < kCandidates && r > 0.0; ++k) r = std::min(r, RewardTwoPoint(ct.p[k], ct.a_user_w, lambda));
    return r;
  }

  // The DP's maximum of sum_n (reward - lambda P dt); `slack`: the cells'
  // step-length slack (the bound), else exact lengths (a flyable path).
  double F(double lambda, bool slack, std::vector<int>* path) const {
    const double h = grid_.h, vdt = s_.mission.max_speed_mps * dt_;
    const double pad = slack ? h * std::sqrt(2.0) + kStepTolerance_m : 0.0;
    std::vector<Step> steps;
    const int k = static_cast<int>(std::ceil((vdt + pad) / h));  // the distance test below decides
    for (int di = -k; di <= k; ++di) {
      for (int dj = -k; dj <= k; ++dj) {
        const double d = h * std::hypot(di, dj);
        if (d > vdt + pad + 1e-12) continue;
        steps.push_back({di, dj, slack ? LeastPower(d - pad, d + pad) : PropulsionPower_w(s_.propulsion, d / dt_)});
      }
    }
    const int cells = grid_.nx * grid_.ny, N = s_.mission.num_slots;
    std::vector<double> reward(cells);
    for (int c = 0; c < cells; ++c) reward[c] = Reward(c, lambda);
    std::vector<double> V(cells, kMinusInf), W(cells);
    V[start_] = 0.0;
    std::vector<std::vector<int>> from;
    if (path) from.assign(N, std::vector<int>(cells, -1));
    for (int n = 1; n <= N; ++n) {
      std::fill(W.begin(), W.end(), kMinusInf);
      for (std::size_t si = 0; si < steps.size(); ++si) {
        const Step& st = steps[si];
        const double cost = lambda * st.power_w * dt_;
        const int i0 = std::max(0, st.di), i1 = grid_.nx + std::min(0, st.di);
        const int j0 = std::max(0, st.dj), j1 = grid_.ny + std::min(0, st.dj);
        for (int i = i0; i < i1; ++i) {
          const int src = (i - st.di) * grid_.ny - st.dj;  // V[src + j] is cell (i - di, j - dj)
          for (int j = j0; j < j1; ++j) {
            const double cand = V[src + j] - cost;
            if (cand > W[i * grid_.ny + j]) {
              W[i * grid_.ny + j] = cand;
              if (path) from[n - 1][i * grid_.ny + j] = static_cast<int>(si);
            }
          }
        }
      }
      for (int c = 0; c < cells; ++c) V[c] = W[c] + (n == N && c != end_ ? 0.0 : reward[c]);
    }
    if (path) {
      if (V[end_] == kMinusInf) {
        throw std::runtime_error("no path on this grid reaches q_F within the speed limit: use a finer grid");
      }
      path->assign(N + 1, end_);
      for (int n = N; n >= 1; --n) {
        const Step& st = steps[from[n - 1][(*path)[n]]];
        (*path)[n - 1] = (*path)[n] - st.di * grid_.ny - st.dj;
      }
    }
    return V[end_];
  }

  SlotScorer scorer_;
  const Scenario& s_;  // scorer_'s
  double dt_{1.0}, v_min_{0.0}, ru0_{0.0};
  Grid grid_{};
  int start_{0}, end_{0};
  bool end_on_centre_{false};
  bool two_point_{false};
  double user_signal_w_{0.0}, noise_user_w_{0.0};
  std::vector<CellTerms> terms_;
};

}  // namespace

int main(int argc, char** argv) {
  // SCENARIO [GRID_M] [PATH_PLAN.csv] [--two-point] [--check PLAN.csv]
  std::vector<std::string> pos;
  std::string check;
  int probe = 0;
  bool two_point = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--two-point") {
      two_point = true;
    } else if (a == "--check" && i + 1 < argc) {
      check = argv[++i];
    } else if (a == "--probe" && i + 1 < argc) {
      probe = std::atoi(argv[++i]);
    } else if (a.rfind("--", 0) == 0) {
      pos.clear();  // an unknown flag: the usage below
      break;
    } else {
      pos.push_back(a);
    }
  }
  if (pos.empty() || pos.size() > 3 || ((!check.empty() || probe > 0) && pos.size() > 2)) {
    std::fprintf(stderr,
                 "usage: %s SCENARIO.yaml [GRID_M, default 4] [PATH_PLAN.csv] [--two-point]\n"
                 "       %s SCENARIO.yaml GRID_M --check PLAN.csv [--two-point]   (the relaxation's promise on a real plan)\n"
                 "       %s SCENARIO.yaml GRID_M --probe N --two-point   (the two-point reward against N adversarial beams)\n"
                 "  --two-point  also bound the beam's gain by the user's direction (tighter, ~100x slower:\n"
                 "               96 s at 8 m on the paper scenario; no effect with a map)\n",
                 argv[0], argv[0], argv[0]);
    return 2;
  }
  try {
    const uavsec::World world = uavsec::LoadWorld(uavsec::LoadScenarioFile(pos[0]));
    const uavsec::Scenario& s = world.scenario();
    const double h = pos.size() > 1 ? std::atof(pos[1].c_str()) : 4.0;
    if (!(h > 0)) {
      std::fprintf(stderr, "grid step must be > 0\n");
      return 2;
    }
    if (!check.empty()) {
      const uavsec::Plan plan = uavsec::ReadPlanCsv(check, s.num_ma_elements(), s.mission.num_slots);
      const std::vector<std::string> bad = Relaxation(world, h, two_point).Check(plan);
      for (const std::string& b : bad) std::printf("%s\n", b.c_str());
      std::printf("check %s: %s\n", check.c_str(), bad.empty() ? "every slot and step holds" : "FAILED");
      return bad.empty() ? 0 : 1;
    }
    if (probe > 0) {
      const std::vector<std::string> bad = Relaxation(world, h, two_point).Probe(probe, 0.044);
      for (const std::string& b : bad) std::printf("%s\n", b.c_str());
      std::printf("probe (%d beams): %s\n", probe, bad.empty() ? "every reward holds" : "FAILED");
      return bad.empty() ? 0 : 1;
    }
    const Relaxation relaxation(world, h, two_point);
    // The full-gain bound is cheap and an upper bound of the two-point one: the bracket's top.
    const double bound = two_point ? relaxation.UpperBound(Relaxation(world, h, false).UpperBound()) : relaxation.UpperBound();
    // Rounded up: the printed number is itself a bound.
    std::printf("upper bound of the worst-case SEE of every plan (grid %g m%s): %.6f bit/Hz/J\n", h,
                two_point ? ", two-point" : "", std::ceil(bound * 1e6) / 1e6);
    if (pos.size() > 2) {
      uavsec::WritePlanCsv(pos[2], relaxation.BestPath(bound));
      std::printf("the relaxation's best path: %s\n", pos[2].c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
