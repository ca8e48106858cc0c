// An upper bound of the worst-case SEE that ANY plan can reach on a
// scenario, by a relaxation solved globally over the path (docs/results.md,
// "How far from the best robust plan"). Not a test: a study tool, ~2 s on
// the paper scenario at the default 4 m grid.
//   ./build/bench/uavsec_robust_relaxation SCENARIO.yaml [grid m, default 4] [PATH_PLAN.csv]
//
// The relaxation, each step giving away something a real plan must pay:
//  - the eve stands at ONE point p*(cell) of the disk (any point's rate is
//    at most the disk's maximum), the one hardest to jam from the cell by
//    the ratio S_p d^alpha (S_p the BS signal, d the UAV-eve distance);
//  - the beam reaches p* with the full array gain, |g^H w|^2 <= K |w|^2,
//    whatever the panel's angles (and without nulling the user, who is
//    taken unjammed: r_u <= r_u(w = 0));
//  - jamming at p* by the map's factor 1 (blockage only lowers it), and
//    the rotation energy dropped (>= 0); transmission costs P_J |w|^2 dt;
//  - keep-outs ignored (more paths, a larger maximum).
// Per slot and cell, the best |w|^2 = rho in [0, 1] of
//   dt [r_u - log2(1 + S / (a rho + sigma^2))]^+ - lambda P_J rho dt
// has a closed form (the bracket is concave in rho); `a` is taken at the
// cell's point nearest to p*, so the cell's value bounds every position in
// it. Paths: dynamic programming over the cells of a grid at the altitude,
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
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/plan.hpp"
#include "models/propulsion.hpp"
#include "models/slot_scorer.hpp"
#include "models/worst_case.hpp"
#include "sim/plan_csv.hpp"
#include "sim/scenario_yaml.hpp"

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
  Relaxation(const Scenario& s, double h) : s_(s), scorer_(s) {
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

  // The bound: the least lambda found with F(lambda) <= 0.
  double UpperBound() const {
    double lo = 0.0, hi = 1.0, at_hi = F(hi, true, nullptr);
    while (at_hi > 0.0) hi *= 2.0, at_hi = F(hi, true, nullptr);
    if (at_hi == kMinusInf) throw std::runtime_error("no cell path reaches q_F: the grid is too coarse");
    for (int it = 0; it < 40; ++it) {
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

  void BuildCells() {
    // The altitude may be off by the plan tolerance: the lower, the more jamming.
    const double h = grid_.h, alt = s_.mission.altitude_m - kStepTolerance_m;
    const Eigen::Vector3d& c = s_.eve.nominal_position_m;
    const double eps = s_.eve.radius_m;
    // Disk points at 1 m (any point gives a valid bound; a denser set only a tighter one).
    struct DiskPoint {
      double x, y, signal_w;
    };
    std::vector<DiskPoint> disk;
    for (double dx = -eps; dx <= eps; dx += 1.0) {
      for (double dy = -eps; dy <= eps; dy += 1.0) {
        if (dx * dx + dy * dy <= eps * eps) disk.push_back({c.x() + dx, c.y() + dy, scorer_.EveSignal_w(c.x() + dx, c.y() + dy)});
      }
    }
    const double alpha = s_.path_loss.jammer_eve;
    const double gain = s_.jammer.power_w * s_.beta0() * s_.num_ma_elements();
    const int K = s_.num_ma_elements();
    const SlotState st = scorer_.PrepareSlot(s_.mission.start_m, s_.initial_angles_rad,
                                             Eigen::VectorXcd::Zero(K));
    ru0_ = scorer_.UserRate_bps_per_hz(st);  // the BS -> user link does not depend on the UAV
    const int cells = grid_.nx * grid_.ny;
    signal_.resize(cells);
    a_.resize(cells);
    for (int i = 0; i < grid_.nx; ++i) {
      for (int j = 0; j < grid_.ny; ++j) {
        const double x = grid_.X(i), y = grid_.Y(j);
        double best = kMinusInf;
        const DiskPoint* star = nullptr;
        for (const DiskPoint& p : disk) {
          const double d2 = (x - p.x) * (x - p.x) + (y - p.y) * (y - p.y) + alt * alt;
          const double score = std::log(p.signal_w) + 0.5 * alpha * std::log(d2);
          if (score > best) best = score, star = &p;
        }
        // The cell's point nearest to p*: the largest jamming any position in the cell gives it.
        const double nx = std::clamp(star->x, x - h / 2, x + h / 2), ny = std::clamp(star->y, y - h / 2, y + h / 2);
        const double d2 = (nx - star->x) * (nx - star->x) + (ny - star->y) * (ny - star->y) + alt * alt;
        signal_[i * grid_.ny + j] = star->signal_w;
        a_[i * grid_.ny + j] = gain * std::pow(d2, -alpha / 2);
      }
    }
  }

  // max over rho in [0, 1] of dt [r_u - r_e(rho)]^+ - lambda P_J rho dt.
  double Reward(int cell, double lambda) const {
    const double S = signal_[cell], a = a_[cell], sigma = scorer_.noise_eve_w(), pj = s_.jammer.power_w;
    const double x = 0.5 * (-S + std::sqrt(S * S + 4.0 * S * a / (std::log(2.0) * lambda * pj)));
    const double rho = std::clamp((x - sigma) / a, 0.0, kRhoMax);
    const double f = dt_ * (ru0_ - std::log2(1.0 + S / (a * rho + sigma))) - lambda * pj * rho * dt_;
    return std::max(f, 0.0);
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

  const Scenario& s_;
  SlotScorer scorer_;
  double dt_{1.0}, v_min_{0.0}, ru0_{0.0};
  Grid grid_{};
  int start_{0}, end_{0};
  bool end_on_centre_{false};
  std::vector<double> signal_, a_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml [grid step m, default 4] [PATH_PLAN.csv]\n"
                         "       %s SCENARIO.yaml GRID_M --check PLAN.csv   (the relaxation's promise on a real plan)\n",
                 argv[0], argv[0]);
    return 2;
  }
  try {
    const uavsec::Scenario s = uavsec::LoadScenarioFile(argv[1]);
    if (argc > 4 && std::string(argv[3]) == "--check") {
      const double h = std::atof(argv[2]);
      if (!(h > 0)) {
        std::fprintf(stderr, "grid step must be > 0\n");
        return 2;
      }
      const uavsec::Plan plan = uavsec::ReadPlanCsv(argv[4], s.num_ma_elements(), s.mission.num_slots);
      const std::vector<std::string> bad = Relaxation(s, h).Check(plan);
      for (const std::string& b : bad) std::printf("%s\n", b.c_str());
      std::printf("check %s: %s\n", argv[4], bad.empty() ? "every slot and step holds" : "FAILED");
      return bad.empty() ? 0 : 1;
    }
    const double h = argc > 2 ? std::atof(argv[2]) : 4.0;
    if (!(h > 0)) {
      std::fprintf(stderr, "grid step must be > 0\n");
      return 2;
    }
    const Relaxation relaxation(s, h);
    const double bound = relaxation.UpperBound();
    // Rounded up: the printed number is itself a bound.
    std::printf("upper bound of the worst-case SEE of every plan (grid %g m): %.6f bit/Hz/J\n", h,
                std::ceil(bound * 1e6) / 1e6);
    if (argc > 3) {
      uavsec::WritePlanCsv(argv[3], relaxation.BestPath(bound));
      std::printf("the relaxation's best path: %s\n", argv[3]);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
