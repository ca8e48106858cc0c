#include "sim/drivers/monte_carlo_driver.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "models/eve_batch.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/linked_libraries.hpp"

namespace uavsec {

MonteCarloOutcome RunMonteCarloJob(const MonteCarloJob& job, const MonteCarloRanks& ranks,
                                   const std::function<void()>& before_trials, const MonteCarloProgress& progress) {
  using namespace std::chrono;
  if (job.world == nullptr) throw std::logic_error("RunMonteCarloJob: no world");
  if (ranks.size > 1 && !ranks.gather) throw std::logic_error("RunMonteCarloJob: several ranks and no gather");
  const auto wall_start = job.started.value_or(steady_clock::now());
  const bool root = ranks.rank == 0;
  const MonteCarloOptions& o = job.options;
  // Each rank keeps its own checkpoint (its own share of the trials).
  const std::string checkpoint =
      job.checkpoint.empty() || ranks.size == 1
          ? job.checkpoint
          : job.checkpoint + ".rank" + std::to_string(ranks.rank) + "of" + std::to_string(ranks.size);
  const auto owns = [&](std::int64_t i) { return i % ranks.size == ranks.rank; };
  std::vector<Trial> trials;
  if (!checkpoint.empty()) {
    for (Trial& t : ReadCheckpoint(checkpoint, job.description)) {
      if (t.index < o.samples && owns(t.index)) trials.push_back(std::move(t));
    }
  }
  if (root && before_trials) before_trials();
  std::vector<std::int64_t> skip;
  for (const Trial& t : trials) skip.push_back(t.index);
  std::sort(skip.begin(), skip.end());
  MonteCarloOutcome out;
  out.resumed_trials = trials.size();

  // Checkpoint: every finished trial, rewritten atomically at most every
  // two seconds (and at the end), so a kill loses at most that much work.
  auto last_flush = steady_clock::now();
  auto flush = [&] {
    if (checkpoint.empty()) return;
    std::vector<Trial> sorted = trials;
    std::sort(sorted.begin(), sorted.end(), [](const auto& x, const auto& y) { return x.index < y.index; });
    WriteCheckpoint(checkpoint, job.description, sorted);
    last_flush = steady_clock::now();
  };
  std::vector<double> bound_see;
  RunTrials(
      *job.world, job.planners, o, skip, owns,
      [&](const std::vector<Trial>& batch) {
        trials.insert(trials.end(), batch.begin(), batch.end());
        if (steady_clock::now() - last_flush > seconds(2)) flush();
      },
      progress, &bound_see);
  flush();
  const int num_planners = static_cast<int>(job.planners.size());
  if (ranks.size > 1) trials = ranks.gather(trials, num_planners);
  if (!root) return out;
  std::sort(trials.begin(), trials.end(), [](const auto& x, const auto& y) { return x.index < y.index; });

  std::vector<std::string> names;
  for (const MonteCarloPlanner& p : job.planners) names.push_back(p.name);
  const int num_slots = job.world->scenario().mission.num_slots;
  out.stats = Summarize(names, trials, num_slots);
  for (std::size_t k = 0; k < out.stats.size(); ++k) {
    out.stats[k].bound_see = k < bound_see.size() ? bound_see[k] : std::nan("");
  }
  const std::filesystem::path dir(job.out_dir);
  const bool replan = o.mode == MonteCarloOptions::Mode::kReplan;
  WriteFileAtomically((dir / "trials.csv").string(), TrialsCsv(names, trials, replan));
  WriteFileAtomically((dir / "montecarlo.json").string(),
                      MonteCarloJson(job.description, job.scenario_source, o.samples, out.stats, num_slots));
  char host[256] = "";
  ::gethostname(host, sizeof host - 1);
  const nlohmann::json info = {
      {"wall_time_s", duration<double>(steady_clock::now() - wall_start).count()},
      {"threads", o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency())},
      {"mpi_ranks", ranks.size},
      {"host", host},
      {"resumed_trials", out.resumed_trials},
      {"uavsec_version", UAVSEC_VERSION},
      {"linear_algebra", LinearAlgebraJson()},
      // The batched eve evaluation's instruction set: CPUs with other SIMD
      // units may differ in the last bits (models/eve_batch.hpp).
      {"simd_instruction_set", EveBatchInstructionSet()}};
  WriteFileAtomically((dir / "run-info.json").string(), info.dump(2) + "\n");
  out.wrote_outputs = true;
  return out;
}

}  // namespace uavsec
