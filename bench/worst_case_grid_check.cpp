// The worst-case search of `uavsec eval` against a dense grid over the eve
// disk, slot by slot, for one plan (docs/results.md, "Urban": in a city the
// search misses maxima that a 0.1 m grid finds). Not a test: a 0.1 m grid
// over a 50 m disk is ~785 000 eve positions a slot, about a second per slot.
//   ./build/bench/uavsec_worst_case_grid_check SCENARIO.yaml PLAN.csv [grid step m, default 0.1]
// Prints every slot where the grid beats the search by more than 1e-6
// bit/s/Hz, and the mission's secrecy (sum over slots of [r_u - r_e]^+) with
// each; a grid's maximum is itself only a lower bound of the true one.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "models/worst_case.hpp"
#include "sim/io/map_io.hpp"
#include "sim/io/plan_csv.hpp"
#include "sim/io/scenario_yaml.hpp"

int main(int argc, char** argv) {
  using namespace uavsec;
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml PLAN.csv [grid step m, default 0.1]\n", argv[0]);
    return 2;
  }
  try {
    const World world = LoadWorld(LoadScenarioFile(argv[1]));
    const Scenario& s = world.scenario();
    const Plan plan = ReadPlanCsv(argv[2], s.num_ma_elements(), s.mission.num_slots);
    const double step_m = argc > 3 ? std::atof(argv[3]) : 0.1;
    if (!(step_m > 0)) {
      std::fprintf(stderr, "grid step must be > 0\n");
      return 2;
    }
    const SlotScorer scorer(world);
    WorstCaseSearch search(scorer);
    const Eigen::Vector3d& c = s.eve.nominal_position_m;
    const double eps = s.eve.radius_m;
    const int half = static_cast<int>(eps / step_m);
    double largest = 0.0, secrecy_search = 0.0, secrecy_grid = 0.0;
    int short_slots = 0;
    for (int n = 1; n <= s.mission.num_slots; ++n) {
      const PlanRow& r = plan.rows[n];
      const SlotState slot = scorer.PrepareSlot(r.q_m, r.phi_rad, r.w);
      const WorstCaseResult found = search.Find(slot);
      double best = found.rate_bps_per_hz, bx = found.position_m.x(), by = found.position_m.y();
      double grid = 0.0;
      for (int i = -half; i <= half; ++i) {
        for (int j = -half; j <= half; ++j) {
          const double x = i * step_m, y = j * step_m;
          if (x * x + y * y > eps * eps) continue;
          const double v = scorer.EveRate_bps_per_hz(slot, c.x() + x, c.y() + y);
          if (v > grid) grid = v;
          if (v > best) best = v, bx = c.x() + x, by = c.y() + y;
        }
      }
      const double gap = grid - found.rate_bps_per_hz;
      largest = std::max(largest, gap);
      const double r_u = scorer.UserRate_bps_per_hz(slot);
      secrecy_search += std::max(0.0, r_u - found.rate_bps_per_hz);
      secrecy_grid += std::max(0.0, r_u - best);
      if (gap > 1e-6) {
        ++short_slots;
        std::printf("slot %2d: search %.6f at (%.4f, %.4f), grid %.6f at (%.2f, %.2f): short by %.4f bit/s/Hz\n", n,
                    found.rate_bps_per_hz, found.position_m.x(), found.position_m.y(), grid, bx, by, gap);
      }
    }
    std::printf("%d of %d slots short; largest shortfall %.4f bit/s/Hz; mission secrecy %.4f bit/Hz by the search, "
                "%.4f with the grid's maxima (x %.4f)\n",
                short_slots, s.mission.num_slots, largest, secrecy_search, secrecy_grid,
                secrecy_grid / secrecy_search);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
