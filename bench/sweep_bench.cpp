// `uavsec sweep`'s throughput (issue 16): a 20-point sweep of the four
// paper planners on the paper scenario (P_J from 0.1 to 30 W, geometric),
// every point in a forked worker, as `uavsec sweep --vary
// jammer.power_w=0.1:30:log20` runs it. Wall time (UseRealTime): the work
// is in child processes, which the process CPU clock does not see.

#include <benchmark/benchmark.h>

#include "planners/registry.hpp"
#include "sim/drivers/sweep.hpp"

namespace uavsec {
namespace {

void BM_Sweep20Points(benchmark::State& state) {
  const std::vector<SweepAxis> axes = {ParseSweepAxis("jammer.power_w=0.1:30:log20")};
  const std::vector<SweepPoint> points = BuildSweepPoints(PaperScenario(), axes);
  std::vector<SweepPlanner> planners;
  for (const char* name : {"proposed", "eve-oriented", "direct", "fixed-antenna"}) {
    planners.push_back({name, {}, "", [name](const World&) { return MakeBuiltInPlanner(name); }});
  }
  const std::vector<World> worlds = BuildSweepWorlds(points, planners);
  SweepOptions o;
  o.threads = static_cast<int>(state.range(0));
  const std::string d = SweepDescription(PaperScenario(), axes, planners, o);
  for (auto _ : state) {
    const SweepResults r = RunSweep(points, worlds, planners, o, d, "paper", {}, {}, {});
    benchmark::DoNotOptimize(r.points.data());
  }
  state.counters["points"] = static_cast<double>(points.size());
  state.counters["points_per_s"] = benchmark::Counter(static_cast<double>(points.size()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sweep20Points)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace
}  // namespace uavsec
