#include "sim/drivers/sweep.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "sim/drivers/compare.hpp"
#include "sim/eve_sampler.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/io/input_error.hpp"
#include "sim/io/map_io.hpp"
#include "sim/io/scenario_yaml.hpp"
#include "sim/io/sweep_output.hpp"
#include "sim/monte_carlo.hpp"
#include "sim/monte_carlo_summary.hpp"
#include "sim/worker_processes.hpp"

namespace uavsec {

void SweepOptions::Validate() const {
  if (mc_samples < 0) throw std::invalid_argument("sweep: --mc-samples " + std::to_string(mc_samples) + ": must be >= 0");
  if (threads < 0) throw std::invalid_argument("sweep: --threads " + std::to_string(threads) + ": must be >= 0");
  if (engine.evaluator.certify && !engine.evaluator.worst_case) {
    throw std::invalid_argument("sweep: --certify needs the worst case (not --bound-only)");
  }
}

nlohmann::json SweepRunJson(const SweepOptions& options) {
  return {{"worst_case", options.engine.evaluator.worst_case},
          {"certify", options.engine.evaluator.certify},
          {"mc_samples", options.mc_samples},
          {"seed", options.seed}};
}

std::string SweepDescription(const Scenario& base, const std::vector<SweepAxis>& axes,
                             const std::vector<SweepPlanner>& planners, const SweepOptions& options) {
  nlohmann::json d = {{"scenario_fingerprint", ScenarioFingerprint(base)},
                      {"mc_samples", options.mc_samples},
                      {"seed", options.seed},
                      {"worst_case", options.engine.evaluator.worst_case},
                      {"certify", options.engine.evaluator.certify},
                      // Where the kept runs go: a resume into another folder would leave them split.
                      {"keep_runs", options.keep_runs_dir.empty()
                                        ? std::string()
                                        : std::filesystem::absolute(options.keep_runs_dir).lexically_normal().string()}};
  for (const SweepAxis& a : axes) d["axes"].push_back({{"keys", a.keys}, {"values", a.values}});
  for (const SweepPlanner& p : planners) {
    d["planners"].push_back({{"name", p.name}, {"options", p.options}, {"plugin", p.plugin}});
  }
  return d.dump();
}

namespace {

// One point: compare's run of every planner, then the Monte Carlo draws
// scored on each plan. The result as one line of JSON (exact numbers).
std::string RunPoint(const SweepPoint& point, const World& world, const std::vector<SweepPlanner>& planners,
                     const SweepOptions& options, const std::string& source) {
  std::vector<CompareEntry> entries;
  for (const SweepPlanner& p : planners) entries.push_back({p.make(world), p.options, p.plugin});
  const Comparison c = RunComparison(world, entries, options.engine);
  nlohmann::json out = {{"index", point.index},
                        {"ceiling_bit_per_hz_per_j", c.ceiling.see_bit_per_hz_per_j},
                        {"csv", ComparisonCsv(c)}};
  nlohmann::json& runs = out["planners"] = nlohmann::json::array();
  for (const ComparedPlanner& p : c.planners) {
    nlohmann::json r = {{"name", p.name},
                        {"ok", p.run.ok()},
                        {"planning_time_s", p.run.planning_time_s},
                        {"wall_time_s", p.run.wall_time_s}};
    if (!p.run.ok()) r["error"] = p.run.error;
    runs.push_back(std::move(r));
  }
  if (options.mc_samples > 0) {
    // What `uavsec montecarlo` evaluates: each plan scored at trial i's
    // true eve position (the same draws for the same seed).
    std::vector<std::optional<PointScorer>> scorers;
    std::vector<std::string> names;
    for (const ComparedPlanner& p : c.planners) {
      names.push_back(p.name);
      scorers.emplace_back();
      if (p.run.ok()) {
        scorers.back().emplace(world, p.run.commanded, options.mc_samples >= PointScorer::kLinkMapsFromSamples);
      }
    }
    const EveSampler sampler(world.scenario(), EveDistribution{}, options.seed);
    MonteCarloSummary summary(names, world.scenario().mission.num_slots);
    constexpr std::int64_t kBatch = 512;
    std::vector<Eigen::Vector2d> eve(kBatch);
    std::vector<TrialScore> scores(kBatch);
    std::vector<Trial> trials(kBatch);
    for (std::int64_t first = 0; first < options.mc_samples; first += kBatch) {
      const std::int64_t n = std::min(kBatch, options.mc_samples - first);
      for (std::int64_t j = 0; j < n; ++j) {
        trials[j].index = first + j;
        trials[j].eve_m = eve[j] = sampler.TruePosition(static_cast<std::uint64_t>(first + j));
        trials[j].scores.assign(names.size(), TrialScore{});
      }
      for (std::size_t k = 0; k < scorers.size(); ++k) {
        if (!scorers[k]) continue;
        scorers[k]->ScoreBatch(eve.data(), static_cast<std::size_t>(n), scores.data());
        for (std::int64_t j = 0; j < n; ++j) trials[j].scores[k] = scores[j];
      }
      for (std::int64_t j = 0; j < n; ++j) summary.Add(trials[j]);
    }
    const std::vector<PlannerStatistics> stats = summary.Finish();
    for (std::size_t k = 0; k < stats.size(); ++k) {
      const PlannerStatistics& s = stats[k];
      if (!scorers[k]) {
        runs[k]["mc"] = nullptr;
        continue;
      }
      runs[k]["mc"] = {{"trials", s.trials},         {"mean_see", s.mean_see},
                       {"ci95_low_see", s.ci95_low_see}, {"ci95_high_see", s.ci95_high_see},
                       {"sd_see", s.sd_see},         {"p5_see", s.p5_see},
                       {"p50_see", s.p50_see},       {"p95_see", s.p95_see},
                       {"worst_see", s.worst_see},   {"outage_mission_probability", s.outage_mission_probability}};
    }
  }
  if (!options.keep_runs_dir.empty()) {
    const std::size_t mark = FilesWrittenCount();
    const std::filesystem::path dir = std::filesystem::path(options.keep_runs_dir) / ("point" + std::to_string(point.index));
    WriteComparison(dir.string(), c, world.scenario(), source + " --set " + DescribeSettings(point.settings), options.engine);
    nlohmann::json& files = out["files"] = nlohmann::json::array();
    for (const std::string& f : FilesWrittenSince(mark)) files.push_back(f);
  }
  return out.dump();
}

}  // namespace

std::vector<World> BuildSweepWorlds(const std::vector<SweepPoint>& points, const std::vector<SweepPlanner>& planners) {
  std::vector<World> worlds;
  worlds.reserve(points.size());
  std::string problems;
  for (const SweepPoint& p : points) {
    worlds.push_back(LoadWorld(p.scenario));
    for (const SweepPlanner& sp : planners) {
      try {
        (void)sp.make(worlds.back());
      } catch (const std::exception& e) {
        problems += (problems.empty() ? "" : "\n") + ("sweep point " + std::to_string(p.index) + " (" +
                                                      DescribeSettings(p.settings) + "): planner '" + sp.name + "': " + e.what());
      }
    }
  }
  if (!problems.empty()) throw InputError(problems);
  return worlds;
}

SweepResults RunSweep(const std::vector<SweepPoint>& points, const std::vector<World>& worlds,
                      const std::vector<SweepPlanner>& planners, const SweepOptions& options,
                      const std::string& description, const std::string& source, const SweepRanks& ranks,
                      const std::function<void()>& before_points,
                      const std::function<void(std::int64_t, std::int64_t)>& progress) {
  options.Validate();
  if (ranks.size > 1 && (!ranks.all_true || (ranks.rank == 0 ? !ranks.receive : !ranks.send))) {
    throw std::logic_error("RunSweep: several ranks and no way to send or receive results");
  }
  if (worlds.size() != points.size()) throw std::logic_error("RunSweep: one world per point");
  const std::string checkpoint = options.checkpoint.empty() || ranks.size == 1
                                     ? options.checkpoint
                                     : options.checkpoint + ".rank" + std::to_string(ranks.rank) + "of" +
                                           std::to_string(ranks.size);
  SweepCheckpointContents kept;
  std::optional<std::string> refused;
  try {
    if (!checkpoint.empty()) kept = ReadSweepCheckpoint(checkpoint, description, ranks.rank, ranks.size, points.size());
  } catch (const InputError& e) {
    if (ranks.size == 1) throw;
    refused = e.what();
  }
  // Every rank's checkpoint is good before rank 0 claims the output folder;
  // if one is not, every rank knows it and ends by itself.
  if (ranks.size > 1 && !ranks.all_true(!refused)) {
    throw SweepInputErrorOnEveryRank(
        refused.value_or("sweep: another rank refused its checkpoint (its message names the file); nothing was run"));
  }
  SweepResults out;
  out.resumed_points = static_cast<std::int64_t>(kept.done.size());
  if (ranks.rank == 0 && before_points) before_points();

  std::vector<int> mine, todo;
  for (const SweepPoint& p : points) {
    if (p.index % ranks.size != ranks.rank) continue;
    mine.push_back(p.index);
    if (!kept.done.count(p.index)) todo.push_back(p.index);
  }
  std::map<int, std::string> done = std::move(kept.done);
  SweepCheckpointWriter writer(checkpoint, description, kept.valid_bytes);
  const auto total = static_cast<std::int64_t>(mine.size());
  if (progress) progress(static_cast<std::int64_t>(done.size()), total);
  auto finish = [&](int index, std::string result) {
    writer.Append(result);
    done.emplace(index, std::move(result));
    if (progress) progress(static_cast<std::int64_t>(done.size()), total);
  };
  auto run = [&](int index) {
    return RunPoint(points[static_cast<std::size_t>(index)], worlds[static_cast<std::size_t>(index)], planners, options,
                    source);
  };

  int workers = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  workers = std::max(1, std::min<int>(workers, static_cast<int>(todo.size())));
  out.workers = todo.empty() ? 0 : workers;
  if (workers == 1) {
    for (int index : todo) finish(index, run(index));
  } else {
    // The solvers keep global state (sim/worker_processes.hpp): one point
    // per forked process at a time.
    WorkerProcesses pool(workers, [&](std::int64_t job) { return run(static_cast<int>(job)); }, "sweep point");
    std::size_t next = 0;
    std::size_t finished = 0;
    auto feed = [&] {
      for (int w = 0; w < pool.size() && next < todo.size(); ++w) {
        if (!pool.busy(w)) pool.Submit(w, todo[next++]);
      }
    };
    feed();
    while (finished < todo.size()) {
      const std::optional<WorkerProcesses::Done> d = pool.Wait(-1);
      if (!d) throw std::logic_error("RunSweep: no worker busy with points left");
      if (!d->ok) {
        // Deterministic: run here again, so that its exception leaves with
        // its own type (bad input stays bad input); should it pass here,
        // its result is as good as the worker's would have been.
        finish(static_cast<int>(d->job), run(static_cast<int>(d->job)));
      } else {
        finish(static_cast<int>(d->job), d->bytes);
      }
      ++finished;
      feed();
    }
  }

  if (ranks.rank != 0) {
    for (const auto& [index, text] : done) ranks.send(text);
    return out;
  }
  for (int r = 1; r < ranks.size; ++r) {
    for (std::size_t i = static_cast<std::size_t>(r); i < points.size(); i += static_cast<std::size_t>(ranks.size)) {
      std::string text = ranks.receive(r);
      const int index = nlohmann::json::parse(text).at("index").get<int>();
      if (index % ranks.size != r || done.count(index)) {
        throw std::runtime_error("sweep: rank " + std::to_string(r) + " sent point " + std::to_string(index));
      }
      done.emplace(index, std::move(text));
    }
  }
  if (done.size() != points.size()) throw std::logic_error("RunSweep: points missing after the merge");
  for (auto& [index, text] : done) {
    const nlohmann::json j = nlohmann::json::parse(text);
    for (const nlohmann::json& p : j.at("planners")) out.failed_runs += !p.at("ok").get<bool>();
    if (j.contains("files")) {
      for (const nlohmann::json& f : j.at("files")) out.kept_files.push_back(f.get<std::string>());
    }
    out.points.push_back(std::move(text));
  }
  return out;
}

}  // namespace uavsec
