// Monte Carlo's hot path (docs/performance.md): one eve position scored on
// one slot, array response included, and whole evaluate-mode trials on 1
// and 2 threads.
#include <benchmark/benchmark.h>

#include "models/eve_batch.hpp"
#include "models/keep_out.hpp"
#include "models/rates.hpp"
#include "models/slot_scorer.hpp"
#include "planners/detour_path.hpp"
#include "planners/registry.hpp"
#include "sim/eve_sampler.hpp"
#include "sim/monte_carlo.hpp"

namespace uavsec {
namespace {

// The eve-oriented beam of the straight planner: jamming on in every slot,
// so every evaluation computes the full array response.
Plan JammingPlan(const World& world) {
  const Scenario& s = world.scenario();
  auto p = MakeBuiltInPlanner("straight", {{"beam", "eve"}});
  p->Start(world);
  Plan plan;
  plan.rows.push_back({});
  plan.rows[0].q_m = s.mission.start_m;
  plan.rows[0].phi_rad = s.initial_angles_rad;
  plan.rows[0].w = Eigen::VectorXcd::Zero(s.num_ma_elements());
  for (int n = 1; n <= s.mission.num_slots; ++n) {
    const SlotCommand c = p->Command({n, n * s.dt_s(), {}, {}, {}});
    plan.rows.push_back({n * s.dt_s(), c.q_m, c.phi_rad, c.w});
  }
  return plan;
}

// items/s = eve-slot evaluations per second on one core. One point per
// Score() call: the batched kernels run one useful lane of a vector here.
void BM_EveSlotEvaluations(benchmark::State& state) {
  Scenario s = PaperScenario();
  s.jammer.nx = s.jammer.ny = static_cast<int>(state.range(0));
  const World world = MakeWorld(s);
  const PointScorer scorer(world, JammingPlan(world));
  const EveSampler sampler(s, {}, 1);
  std::uint64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(scorer.Score(sampler.TruePosition(i++)));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * scorer.slots());
}
BENCHMARK(BM_EveSlotEvaluations)->Arg(4)->Arg(8);

// The same through the scalar reference (SlotScorer::EveSignal_w, JammingAt
// and the rates per slot), what Monte Carlo ran before the batched kernels.
void BM_EveSlotEvaluationsScalar(benchmark::State& state) {
  Scenario s = PaperScenario();
  s.jammer.nx = s.jammer.ny = static_cast<int>(state.range(0));
  const World world = MakeWorld(s);
  const SlotScorer scorer(world);
  const Plan plan = JammingPlan(world);
  std::vector<SlotState> slots;
  for (int n = 1; n <= s.mission.num_slots; ++n) slots.push_back(scorer.PrepareSlot(plan.rows[n].q_m, plan.rows[n].phi_rad, plan.rows[n].w));
  const EveSampler sampler(s, {}, 1);
  std::uint64_t i = 0;
  for (auto _ : state) {
    const Eigen::Vector2d e = sampler.TruePosition(i++);
    const double signal_w = scorer.EveSignal_w(e.x(), e.y());
    double sum = 0.0;
    for (const SlotState& slot : slots) {
      sum += SecrecyRate_bps_per_hz(3.0, Rate_bps_per_hz(scorer.EveSinrFrom(signal_w, scorer.JammingAt(slot, e.x(), e.y()).power_w)));
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * s.mission.num_slots);
}
BENCHMARK(BM_EveSlotEvaluationsScalar)->Arg(4)->Arg(8);

// Monte Carlo's way: a chunk of 512 trials' points through every slot
// together (PointScorer::ScoreBatch), SIMD across the points.
void RunBatched(benchmark::State& state, const World& world, const Plan& plan) {
  const PointScorer scorer(world, plan);
  const EveSampler sampler(world.scenario(), {}, 1);
  std::vector<Eigen::Vector2d> eves;
  for (std::uint64_t i = 0; i < 512; ++i) eves.push_back(sampler.TruePosition(i));
  std::vector<TrialScore> out(eves.size());
  for (auto _ : state) {
    scorer.ScoreBatch(eves.data(), eves.size(), out.data());
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * scorer.slots() * 512);
  state.SetLabel(EveBatchInstructionSet());
}

void BM_EveSlotEvaluationsBatched(benchmark::State& state) {
  Scenario s = PaperScenario();
  s.jammer.nx = s.jammer.ny = static_cast<int>(state.range(0));
  const World world = MakeWorld(s);
  RunBatched(state, world, JammingPlan(world));
}
BENCHMARK(BM_EveSlotEvaluationsBatched)->Arg(2)->Arg(4)->Arg(8)->Arg(16);

// The buildings of scenarios/urban.yaml, in code (the benchmark runs from
// any directory).
Scenario UrbanScenario() {
  Scenario s = PaperScenario();
  s.name = "urban";
  s.environment.boxes = {{{40.0, -15.0}, {70.0, 15.0}, 70.0},
                         {{130.0, 35.0}, {190.0, 48.0}, 30.0},
                         {{105.0, 135.0}, {120.0, 160.0}, 25.0}};
  s.environment.cylinders = {{{230.0, -8.0}, 6.0, 60.0}};
  return s;
}

// The same with the map: every eve-slot evaluation casts the UAV -> eve
// ray (the BS -> eve one is cached per trial). The plan flies the
// collision-free detour (the straight line crosses the tower) with the
// straight planner's eve-oriented beams.
Plan UrbanPlan(const World& world) {
  const Scenario& s = world.scenario();
  Plan plan = JammingPlan(world);
  const Plan detour = DetourPathPlan(s, world.keep_outs());
  for (int n = 0; n <= s.mission.num_slots; ++n) plan.rows[n].q_m = detour.rows[n].q_m;
  return plan;
}

void BM_EveSlotEvaluationsUrban(benchmark::State& state) {
  const World world = MakeWorld(UrbanScenario());  // the map built once
  const PointScorer scorer(world, UrbanPlan(world));
  const EveSampler sampler(world.scenario(), {}, 1);
  std::uint64_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(scorer.Score(sampler.TruePosition(i++)));
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * scorer.slots());
}
BENCHMARK(BM_EveSlotEvaluationsUrban);

void BM_EveSlotEvaluationsUrbanBatched(benchmark::State& state) {
  const World world = MakeWorld(UrbanScenario());
  RunBatched(state, world, UrbanPlan(world));
}
BENCHMARK(BM_EveSlotEvaluationsUrbanBatched);

// Whole trials (draw + score), the threads of RunTrials; items/s = eve-slot evaluations.
void BM_EvaluateTrials(benchmark::State& state) {
  const World world = MakeWorld(PaperScenario());
  const Scenario& s = world.scenario();
  const std::vector<MonteCarloPlanner> planners = {
      {"straight", [] { return MakeBuiltInPlanner("straight", {{"beam", "eve"}}); }}};
  MonteCarloOptions o;
  o.samples = 200000;
  o.threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(CollectTrials(world, planners, o).size());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * o.samples * s.mission.num_slots);
}
BENCHMARK(BM_EvaluateTrials)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace uavsec
