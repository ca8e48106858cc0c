// Accuracy study of the worst-case disk search (docs/model.md): the default
// search against the same search made exhaustive (finer grid, tighter
// tolerance, no pruning, no refinement cap) on random slots. Not a test: it
// takes about ten seconds for 300 slots per case.
//   ./build/bench/uavsec_worst_case_accuracy [slots per case] [phase_step_rad]
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <random>

#include "models/worst_case.hpp"

int main(int argc, char** argv) {
  using namespace uavsec;
  const int slots = argc > 1 ? std::atoi(argv[1]) : 300;
  WorstCaseOptions tested;
  if (argc > 2) tested.phase_step_rad = std::atof(argv[2]);
  WorstCaseOptions exhaustive;
  exhaustive.phase_step_rad = 0.3;
  exhaustive.max_refinements = 1000000;
  exhaustive.signal_margin = 8.0;
  exhaustive.tolerance_m = 1e-8;
  std::printf("tested: phase_step_rad %.2f; exhaustive: phase_step_rad 0.30, tolerance 1e-8 m, no pruning\n",
              tested.phase_step_rad);
  for (double power_w : {10.0, 1000.0}) {
    for (int side : {2, 4, 8}) {
      Scenario s = PaperScenario();
      s.jammer.nx = s.jammer.ny = side;
      s.jammer.power_w = power_w;
      const SlotScorer scorer(MakeWorld(s));
      WorstCaseSearch reference(scorer, exhaustive), search(scorer, tested);
      std::mt19937 rng(42);
      std::normal_distribution<double> g;
      std::uniform_real_distribution<double> u(0, 1);
      double worst_shortfall = 0.0, evaluations = 0.0, zeros = 0.0;
      int misses = 0;
      for (int t = 0; t < slots; ++t) {
        const Eigen::Vector3d q(-100 + 400 * u(rng), -100 + 300 * u(rng), 50);
        const Eigen::Vector3d phi(std::numbers::pi * (u(rng) - 0.5), 0, std::numbers::pi * (u(rng) - 0.5));
        Eigen::VectorXcd w(s.num_ma_elements());
        for (auto& x : w) x = {g(rng), g(rng)};
        w *= u(rng) / w.norm();
        const SlotState slot = scorer.PrepareSlot(q, phi, w);
        const WorstCaseResult a = reference.Find(slot), b = search.Find(slot);
        const double shortfall = a.rate_bps_per_hz - b.rate_bps_per_hz;
        worst_shortfall = std::max(worst_shortfall, shortfall);
        misses += shortfall > 1e-5;
        evaluations += b.evaluations;
        zeros += a.jamming_zeros;
      }
      std::printf("P_J %6.0f W, %dx%d: largest shortfall %.2e bit/s/Hz, %d/%d slots short by > 1e-5, "
                  "%.0f evaluations/slot, %.2f zeros/slot\n",
                  power_w, side, side, worst_shortfall, misses, slots, evaluations / slots, zeros / slots);
    }
  }
}
