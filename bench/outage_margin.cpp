// How many Monte Carlo trial-slots lie near the outage threshold (docs/
// performance.md, "BLAS and rounding"): `uavsec montecarlo` counts a slot as
// an outage when r_e >= r_u at the true eve position; a run whose rates move
// by a relative delta (another BLAS: the solvers' accuracy, 1e-4) can flip
// only the trial-slots with |r_u - r_e| <= delta * max(r_u, r_e). This counts
// them for one plan, over the same uniform draws (seed, trial index) as
// `uavsec montecarlo --mode evaluate`. Not a test.
//   ./build/bench/uavsec_outage_margin PLAN.csv [delta = 1e-4] [samples = 100000] [seed = 1] [SCENARIO.yaml]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "models/rates.hpp"
#include "models/slot_scorer.hpp"
#include "sim/eve_sampler.hpp"
#include "sim/io/map_io.hpp"
#include "sim/io/plan_csv.hpp"
#include "sim/io/scenario_yaml.hpp"

int main(int argc, char** argv) {
  using namespace uavsec;
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s PLAN.csv [delta = 1e-4] [samples = 100000] [seed = 1] [SCENARIO.yaml]\n", argv[0]);
    return 2;
  }
  try {
    const double delta = argc > 2 ? std::atof(argv[2]) : 1e-4;
    const long samples = argc > 3 ? std::atol(argv[3]) : 100000;
    const unsigned long seed = argc > 4 ? std::strtoul(argv[4], nullptr, 10) : 1;
    const World world = LoadWorld(argc > 5 ? LoadScenarioFile(argv[5]) : PaperScenario());
    const Scenario& s = world.scenario();
    const Plan plan = ReadPlanCsv(argv[1], s.num_ma_elements(), s.mission.num_slots);
    const SlotScorer scorer(world);
    std::vector<SlotState> slots;
    std::vector<double> rate_user;
    for (int n = 1; n <= s.mission.num_slots; ++n) {
      const PlanRow& r = plan.rows[n];
      slots.push_back(scorer.PrepareSlot(r.q_m, r.phi_rad, r.w));
      rate_user.push_back(scorer.UserRate_bps_per_hz(slots.back()));
    }
    const EveSampler sampler(s, EveDistribution{}, seed);
    long outage = 0, near = 0;
    for (long i = 0; i < samples; ++i) {
      const Eigen::Vector2d e = sampler.TruePosition(static_cast<std::uint64_t>(i));
      const double signal_w = scorer.EveSignal_w(e.x(), e.y());
      for (std::size_t n = 0; n < slots.size(); ++n) {
        const double r_e = Rate_bps_per_hz(scorer.EveSinrFrom(signal_w, scorer.JammingAt(slots[n], e.x(), e.y()).power_w));
        outage += r_e >= rate_user[n];
        near += std::abs(rate_user[n] - r_e) <= delta * std::max(rate_user[n], r_e);
      }
    }
    std::printf("%ld trial-slots: %ld outages, %ld within %.1e relative of the threshold\n",
                samples * static_cast<long>(slots.size()), outage, near, delta);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
