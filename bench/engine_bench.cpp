// Cost of flying one mission through the rotor dynamics (docs/performance.md).
#include <benchmark/benchmark.h>

#include "planners/direct_path.hpp"
#include "planners/straight_planner.hpp"
#include "sim/engine.hpp"

namespace uavsec {
namespace {

// Replays a plan with a sharp turn: the integrator has work to do there.
class TurnPlanner final : public Planner {
 public:
  TurnPlanner() : Planner("turn") {}

 private:
  void DoStart(const World& world) override {
    const Scenario& s = world.scenario();
    plan_ = DirectPathPlan(s);
    const int n_slots = s.mission.num_slots, half = n_slots / 2;
    const Eigen::Vector3d corner(100, 120, s.mission.altitude_m);
    for (int n = 0; n <= n_slots; ++n) {
      const double f = n <= half ? double(n) / half : double(n - half) / (n_slots - half);
      plan_.rows[n].q_m = n <= half ? (1 - f) * s.mission.start_m + f * corner : (1 - f) * corner + f * s.mission.end_m;
    }
  }
  SlotCommand DoCommand(const Observation& o) override {
    return {plan_.rows[o.slot].q_m, plan_.rows[o.slot].phi_rad, plan_.rows[o.slot].w};
  }
  Plan plan_;
};

// Integration and the bound-only scoring of both paths; no worst case (its
// cost is BM_EvaluateWorstCase's).
template <typename P>
void BM_FlyMission(benchmark::State& state) {
  Scenario s = PaperScenario();
  s.mission.num_slots = static_cast<int>(state.range(0));
  EngineOptions o;
  o.evaluator.worst_case = false;
  const Engine engine(MakeWorld(s), o);
  long steps = 0;
  for (auto _ : state) {
    P planner;
    const RunResult r = engine.Run(planner);
    benchmark::DoNotOptimize(r.flown_eval.totals.total_energy_j);
    steps = r.integrator_steps;
  }
  state.counters["integrator_steps"] = static_cast<double>(steps);
}
BENCHMARK_TEMPLATE(BM_FlyMission, StraightPlanner)->Arg(40)->Arg(160)->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_FlyMission, TurnPlanner)->Arg(40)->Arg(160)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace uavsec
