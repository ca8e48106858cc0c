// Cost of the AO planners (docs/performance.md): the full proposed AO on
// the paper scenario, its growth with slots and array size, and the time
// per block. One core (the planners are single-threaded).
#include <benchmark/benchmark.h>

#include "models/slot_scorer.hpp"
#include "planners/ao/ao_planner.hpp"
#include "planners/ao/objective.hpp"
#include "planners/registry.hpp"

namespace uavsec {
namespace {

// Reports the time per block summed over the AO iterations and the SEE.
void Counters(benchmark::State& state, const AoPlanner& p) {
  double traj = 0.0, angle = 0.0, beam = 0.0;
  for (const PlannerIteration& it : p.iterations()) {
    traj += it.trajectory_time_s;
    angle += it.angle_time_s;
    beam += it.beam_time_s;
  }
  state.counters["trajectory_s"] = traj;
  state.counters["angle_s"] = angle;
  state.counters["beam_s"] = beam;
  state.counters["ao_iterations"] = p.iterations().back().iteration;
  state.counters["see_bound"] = p.iterations().back().see_bound_bit_per_hz_per_j;
}

void RunAo(benchmark::State& state, const char* name, const Scenario& s) {
  for (auto _ : state) {
    auto planner = MakeBuiltInPlanner(name);
    planner->Start(MakeWorld(s));
    Counters(state, dynamic_cast<const AoPlanner&>(*planner));
  }
}

// The paper scenario, each of the four planners.
void BM_PaperScenario(benchmark::State& state, const char* name) { RunAo(state, name, PaperScenario()); }
BENCHMARK_CAPTURE(BM_PaperScenario, proposed, "proposed")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_PaperScenario, eve_oriented, "eve-oriented")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_PaperScenario, direct, "direct")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_PaperScenario, fixed_antenna, "fixed-antenna")->Unit(benchmark::kMillisecond)->Iterations(3);

// The proposed AO with each beam solver (issue 15): CSDP, the reference,
// against the exact 3-unknown barrier solver (planners/ao/beam_surrogate.hpp).
void BM_ProposedBeamSolver(benchmark::State& state, const char* solver) {
  for (auto _ : state) {
    auto planner = MakeBuiltInPlanner("proposed", {{"beam_solver", solver}});
    planner->Start(MakeWorld(PaperScenario()));
    Counters(state, dynamic_cast<const AoPlanner&>(*planner));
  }
}
BENCHMARK_CAPTURE(BM_ProposedBeamSolver, csdp, "csdp")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_ProposedBeamSolver, barrier, "barrier")->Unit(benchmark::kMillisecond)->Iterations(3);

// The robust planner (proposed with objective=worst): issue 12's target is
// <= 5 s on one core. Counters as above plus the worst-case SEE.
void BM_Robust(benchmark::State& state, int slots, int array) {
  Scenario s = PaperScenario();
  s.mission.num_slots = slots;
  s.jammer.nx = s.jammer.ny = array;
  for (auto _ : state) {
    auto planner = MakeBuiltInPlanner("robust");
    planner->Start(MakeWorld(s));
    const auto& p = dynamic_cast<const AoPlanner&>(*planner);
    Counters(state, p);
    const SlotScorer scorer(MakeWorld(s));
    WorstObjective worst(scorer);
    state.counters["see_worst"] = worst.Score(p.plan()).see_bit_per_hz_per_j;
  }
}
BENCHMARK_CAPTURE(BM_Robust, paper, 40, 4)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Robust, slots_20, 20, 4)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Robust, array_2x2, 40, 2)->Unit(benchmark::kMillisecond)->Iterations(1);

// Proposed AO with N slots over the same 40 s mission.
void BM_ProposedSlots(benchmark::State& state) {
  Scenario s = PaperScenario();
  s.mission.num_slots = static_cast<int>(state.range(0));
  RunAo(state, "proposed", s);
}
BENCHMARK(BM_ProposedSlots)->Arg(20)->Arg(40)->Arg(80)->Arg(160)->Unit(benchmark::kMillisecond)->Iterations(1);

// Proposed AO with an n x n array (4, 16, 64 elements).
void BM_ProposedArray(benchmark::State& state) {
  Scenario s = PaperScenario();
  s.jammer.nx = s.jammer.ny = static_cast<int>(state.range(0));
  RunAo(state, "proposed", s);
}
BENCHMARK(BM_ProposedArray)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace uavsec
