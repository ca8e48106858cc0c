// Timings of the evaluator (docs/performance.md). Never run by the tests.
//   ./build/bench/uavsec_bench --benchmark_min_time=1
#include <random>

#include <benchmark/benchmark.h>

#include "models/rotation.hpp"
#include "planners/direct_path.hpp"
#include "sim/evaluator.hpp"
#include "sim/io/plan_csv.hpp"
#include "sim/io/scenario_yaml.hpp"

namespace uavsec {
namespace {

Scenario BenchScenario(int num_slots, int side) {
  Scenario s = PaperScenario();
  s.mission.num_slots = num_slots;  // T stays 40 s
  s.jammer.nx = s.jammer.ny = side;
  return s;
}

// The direct path with the panel aimed at the nominal eve (within the rate
// limit) and a random unit jamming beam in every slot: the worst case then
// has to search for jamming nulls, the expensive part.
Plan JammingPlan(const Scenario& s, unsigned seed) {
  Plan p = DirectPathPlan(s);
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  const double max_step = s.ma_rotation.omega_x_rad_per_s * s.dt_s();
  for (int n = 1; n <= s.mission.num_slots; ++n) {
    const Eigen::Vector3d aim = BoresightAngles((s.eve.nominal_position_m - p.rows[n].q_m).normalized());
    const Eigen::Vector3d step = (aim - p.rows[n - 1].phi_rad).cwiseMax(-max_step).cwiseMin(max_step);
    p.rows[n].phi_rad = p.rows[n - 1].phi_rad + step;
    for (auto& w : p.rows[n].w) w = {g(rng), g(rng)};
    p.rows[n].w.normalize();
  }
  return p;
}

// The timed loop of the worst-case benchmarks, with its eve evaluations per slot.
void RunEvaluate(benchmark::State& state, const Evaluator& evaluator, const Plan& plan, int num_slots) {
  long evaluations = 0;
  for (auto _ : state) {
    const Evaluation ev = evaluator.Evaluate(plan);
    benchmark::DoNotOptimize(ev.totals.see_worst_bit_per_hz_per_j);
    evaluations = 0;
    for (const SlotMetrics& m : ev.slots) evaluations += m.worst_case_evaluations;
  }
  state.counters["eve_evals_per_slot"] = static_cast<double>(evaluations) / num_slots;
}

void BM_EvaluateWorstCase(benchmark::State& state) {
  const Scenario s = BenchScenario(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const Evaluator evaluator(MakeWorld(s));
  RunEvaluate(state, evaluator, JammingPlan(s, 1), s.mission.num_slots);
  state.counters["slots"] = s.mission.num_slots;
  state.counters["elements"] = s.num_ma_elements();
}
// The acceptance figure: 40 slots, 4 x 4 array.
BENCHMARK(BM_EvaluateWorstCase)->Args({40, 4})->Unit(benchmark::kMillisecond);
// Growth with the number of slots (4 x 4) and with the array size (40 slots).
BENCHMARK(BM_EvaluateWorstCase)->Args({10, 4})->Args({20, 4})->Args({80, 4})->Args({160, 4})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EvaluateWorstCase)->Args({40, 2})->Args({40, 8})->Unit(benchmark::kMillisecond);

// Zero-forcing beams (null at the user, the rest toward the nominal eve:
// what the bound's beam block converges to) on the JammingPlan's path and angles.
Plan ZeroForcingPlan(const Scenario& s) {
  Plan p = JammingPlan(s, 1);
  const SlotScorer scorer(MakeWorld(s));
  for (int n = 1; n <= s.mission.num_slots; ++n) {
    const BoundLinkBudget b = scorer.BoundBudget(p.rows[n].q_m, p.rows[n].phi_rad);
    const Eigen::VectorXcd w = b.g_eve - b.g_user * (b.g_user.dot(b.g_eve) / b.g_user.squaredNorm());
    p.rows[n].w = w / w.norm();
  }
  return p;
}

// The certificate (uavsec eval --certify): args {slots, array side, beams:
// 0 zero-forcing, 1 random}.
void BM_EvaluateCertified(benchmark::State& state) {
  const Scenario s = BenchScenario(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const Plan plan = state.range(2) == 0 ? ZeroForcingPlan(s) : JammingPlan(s, 1);
  EvaluatorOptions o;
  o.certify = true;
  const Evaluator evaluator(MakeWorld(s), o);
  long cells = 0;
  int uncertified = 0;
  for (auto _ : state) {
    const Evaluation ev = evaluator.Evaluate(plan);
    benchmark::DoNotOptimize(ev.totals.see_certified_bit_per_hz_per_j);
    cells = 0;
    for (const SlotMetrics& m : ev.slots) cells += m.certificate_cells;
    uncertified = ev.totals.uncertified_slots;
  }
  state.counters["cells_per_slot"] = static_cast<double>(cells) / s.mission.num_slots;
  state.counters["uncertified_slots"] = uncertified;
}
BENCHMARK(BM_EvaluateCertified)
    ->Args({40, 4, 0})->Args({40, 4, 1})
    ->Args({10, 4, 0})->Args({20, 4, 0})->Args({80, 4, 0})->Args({160, 4, 0})
    ->Args({40, 2, 0})->Args({40, 8, 0})
    ->Unit(benchmark::kMillisecond);

// The city: the committed urban proposed plan (docs/results.md, "Urban"),
// whose worst case `uavsec eval scenarios/urban.yaml
// docs/figures/urban_plans/proposed.csv` reports. The issue 15 figure:
// 40 slots, 4 x 4, <= 15 ms. Arg 0: as evaluated; 1: bound only (the
// search's share is the difference).
void BM_EvaluateWorstCaseUrban(benchmark::State& state) {
  const std::string root = UAVSEC_SOURCE_DIR;
  const Scenario s = LoadScenarioFile(root + "/scenarios/urban.yaml");
  const Plan plan = ReadPlanCsv(root + "/docs/figures/urban_plans/proposed.csv", s.num_ma_elements(),
                                s.mission.num_slots);
  EvaluatorOptions o;
  o.worst_case = state.range(0) == 0;
  RunEvaluate(state, Evaluator(MakeWorld(s), o), plan, s.mission.num_slots);
}
BENCHMARK(BM_EvaluateWorstCaseUrban)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_EvaluateWorstCaseNoJamming(benchmark::State& state) {
  const Scenario s = PaperScenario();
  const Plan plan = DirectPathPlan(s);
  const Evaluator evaluator(MakeWorld(s));
  for (auto _ : state) benchmark::DoNotOptimize(evaluator.Evaluate(plan).totals.see_worst_bit_per_hz_per_j);
}
BENCHMARK(BM_EvaluateWorstCaseNoJamming)->Unit(benchmark::kMillisecond);

void BM_EvaluateBoundOnly(benchmark::State& state) {
  const Scenario s = PaperScenario();
  const Plan plan = JammingPlan(s, 1);
  EvaluatorOptions o;
  o.worst_case = false;
  const Evaluator evaluator(MakeWorld(s), o);
  for (auto _ : state) benchmark::DoNotOptimize(evaluator.Evaluate(plan).totals.see_bound_bit_per_hz_per_j);
}
BENCHMARK(BM_EvaluateBoundOnly)->Unit(benchmark::kMicrosecond);

// The same with the Evaluator made for each plan, as one evaluate() from
// Python does (bench/python_overhead.py compares the two; docs/performance.md).
void BM_EvaluateBoundOnlyNewEvaluator(benchmark::State& state) {
  const Scenario s = PaperScenario();
  const Plan plan = JammingPlan(s, 1);
  EvaluatorOptions o;
  o.worst_case = false;
  const World world = MakeWorld(s);
  for (auto _ : state) {
    const Evaluator evaluator(world, o);
    benchmark::DoNotOptimize(evaluator.Evaluate(plan).totals.see_bound_bit_per_hz_per_j);
  }
}
BENCHMARK(BM_EvaluateBoundOnlyNewEvaluator)->Unit(benchmark::kMicrosecond);

// The Monte Carlo hot path: one eve position on one prepared slot.
void BM_EveRateOnePoint(benchmark::State& state) {
  const Scenario s = BenchScenario(40, static_cast<int>(state.range(0)));
  const Plan plan = JammingPlan(s, 2);
  const SlotScorer scorer(MakeWorld(s));
  const SlotState slot = scorer.PrepareSlot(plan.rows[20].q_m, plan.rows[20].phi_rad, plan.rows[20].w);
  double x = 150.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(scorer.EveSinr(slot, x, 100.0));
    x = x > 190.0 ? 110.0 : x + 0.37;
  }
}
BENCHMARK(BM_EveRateOnePoint)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace uavsec

BENCHMARK_MAIN();  // one main for every benchmark file of uavsec_bench
