#include "sim/monte_carlo.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "models/eve_batch.hpp"
#include "models/rates.hpp"
#include "models/see_bound.hpp"
#include "models/slot_scorer.hpp"
#include "sim/engine.hpp"

namespace uavsec {

struct PointScorer::Prepared {
  explicit Prepared(const World& w) : scorer(w) {}
  SlotScorer scorer;
  std::vector<SlotState> slots;
  std::vector<double> rate_user;
  double total_energy_j{0.0};
  double dt_s{1.0};
};

PointScorer::PointScorer(const World& world, const Plan& plan) {
  auto p = std::make_shared<Prepared>(world);
  const BoundScore bound = ScorePlanByBound(p->scorer, plan);  // also checks the plan's shape
  p->total_energy_j = bound.total_energy_j;
  p->dt_s = world.scenario().dt_s();
  for (int n = 1; n <= plan.num_slots(); ++n) {
    const PlanRow& r = plan.rows[n];
    p->slots.push_back(p->scorer.PrepareSlot(r.q_m, r.phi_rad, r.w));
    p->rate_user.push_back(bound.slots[n - 1].rate_user_bps_per_hz);
    slots_.push_back(n);
  }
  prepared_ = std::move(p);
}

TrialScore PointScorer::Score(const Eigen::Vector2d& eve) const {
  TrialScore t;
  ScoreBatch(&eve, 1, &t);
  return t;
}

void PointScorer::ScoreBatch(const Eigen::Vector2d* eve, std::size_t n, TrialScore* out) const {
  const Prepared& p = *prepared_;
  // Structure of arrays for the SIMD kernels; at most kBlock points at a
  // time, so the buffers stay in the L1 cache.
  constexpr std::size_t kBlock = 256;
  double x[kBlock], y[kBlock], signal_w[kBlock], jam_w[kBlock], secrecy[kBlock], outage[kBlock];
  for (std::size_t start = 0; start < n; start += kBlock) {
    const std::size_t m = std::min(kBlock, n - start);
    for (std::size_t i = 0; i < m; ++i) {
      x[i] = eve[start + i].x();
      y[i] = eve[start + i].y();
      secrecy[i] = outage[i] = 0.0;
    }
    // The BS's signal at the eve does not depend on the slot: once per point.
    EveSignalsBatch(p.scorer, x, y, m, signal_w);
    for (std::size_t k = 0; k < p.slots.size(); ++k) {
      JammingPowersBatch(p.scorer, p.slots[k], x, y, m, jam_w);
      AddSecrecyRates(p.rate_user[k], p.scorer.noise_eve_w(), signal_w, jam_w, m, secrecy, outage);
    }
    for (std::size_t i = 0; i < m; ++i) {
      TrialScore& t = out[start + i];
      t.ok = true;
      t.outage_slots = static_cast<int>(outage[i]);
      t.secrecy_bit_per_hz = secrecy[i] * p.dt_s;
      t.see_bit_per_hz_per_j = t.secrecy_bit_per_hz / p.total_energy_j;
    }
  }
}

void MonteCarloOptions::Check(const FieldChecker& c) const {
  c.Require(samples >= 1, "samples", std::to_string(samples), "must be >= 1");
  c.Require(threads >= 0, "threads", std::to_string(threads), "must be >= 0 (0: every core)");
  distribution.Check(c.Nested("distribution"));
}

void MonteCarloOptions::Validate() const { ValidateByCheck("MonteCarloOptions", *this); }

namespace {

// A planner that failed on one trial (the engine's report): recorded in
// replan mode. Anything else (a bug, memory) still ends the run.
class PlanFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The commanded plan of one planner flown in `world` (the engine checks
// every command; the worst-case search is not needed here).
Plan PlanWith(const MonteCarloPlanner& p, const World& world, double* bound_see) {
  EngineOptions o;
  o.evaluator.worst_case = false;
  const Engine engine(world, o);
  std::unique_ptr<Planner> planner = p.make();
  const RunResult r = engine.Run(*planner);
  if (!r.ok()) throw PlanFailure(r.error);
  if (bound_see) *bound_see = r.planned.totals.see_bound_bit_per_hz_per_j;
  return r.commanded;
}

}  // namespace

std::vector<Trial> RunTrials(const World& world, const std::vector<MonteCarloPlanner>& planners,
                             const MonteCarloOptions& options, const std::vector<std::int64_t>& skip,
                             const std::function<bool(std::int64_t)>& owns,
                             const std::function<void(const std::vector<Trial>&)>& on_batch,
                             const MonteCarloProgress& progress, std::vector<double>* bound_see) {
  options.Validate();
  const Scenario& scenario = world.scenario();
  const EveSampler sampler(scenario, options.distribution, options.seed);
  const bool replan = options.mode == MonteCarloOptions::Mode::kReplan;

  // evaluate mode: one plan per planner, against the nominal eve.
  std::vector<PointScorer> fixed;
  if (bound_see) bound_see->assign(planners.size(), std::nan(""));
  if (!replan) {
    for (std::size_t k = 0; k < planners.size(); ++k) {
      double see = 0.0;
      try {
        fixed.emplace_back(world, PlanWith(planners[k], world, &see));
      } catch (const PlanFailure& e) {
        // The engine's report of a failed plan: named. Anything else (bad
        // input from the planner's factory, a bug) leaves with its type,
        // so the CLI's exit code still says which it was.
        throw std::runtime_error("planner '" + planners[k].name + "' failed to plan: " + e.what());
      }
      if (bound_see) (*bound_see)[k] = see;
    }
  }

  std::vector<std::int64_t> todo;
  for (std::int64_t i = 0; i < options.samples; ++i) {
    if ((!owns || owns(i)) && !std::binary_search(skip.begin(), skip.end(), i)) todo.push_back(i);
  }
  std::vector<Trial> out(todo.size());

  auto run_trial = [&](std::int64_t index) {  // replan mode
    Trial t;
    t.index = index;
    t.eve_m = sampler.TruePosition(static_cast<std::uint64_t>(index));
    t.estimate_m = sampler.Estimate(static_cast<std::uint64_t>(index), t.eve_m);
    Scenario moved = scenario;
    moved.eve.nominal_position_m = {t.estimate_m.x(), t.estimate_m.y(), 0.0};
    const World believed = world.WithScenario(std::move(moved));  // the same map, not rebuilt
    for (const MonteCarloPlanner& p : planners) {
      try {
        t.scores.push_back(PointScorer(world, PlanWith(p, believed, nullptr)).Score(t.eve_m));
      } catch (const PlanFailure&) {
        t.scores.push_back(TrialScore{});  // ok = false: recorded, not fatal
      }
    }
    return t;
  };

  // Chunks of trials handed out by an atomic counter; results land at their
  // own index, so completion order cannot matter.
  const std::size_t chunk = replan ? 1 : 512;
  const std::size_t num_chunks = (todo.size() + chunk - 1) / chunk;
  int threads = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min<int>(threads, static_cast<int>(std::max<std::size_t>(num_chunks, 1))));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;
  std::condition_variable wake;  // a chunk finished, or a worker failed
  std::vector<std::size_t> finished_chunks;  // not yet handed to on_batch
  std::size_t chunks_finished = 0;
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      const std::size_t c = next.fetch_add(1);
      if (c >= num_chunks || stop) return;
      try {
        const std::size_t begin = c * chunk, end = std::min(todo.size(), (c + 1) * chunk);
        if (replan) {
          for (std::size_t j = begin; j < end; ++j) out[j] = run_trial(todo[j]);
        } else {
          // evaluate mode: the chunk's points through each plan together.
          std::vector<Eigen::Vector2d> eves(end - begin);
          std::vector<TrialScore> scores(end - begin);
          for (std::size_t j = begin; j < end; ++j) {
            out[j].index = todo[j];
            out[j].eve_m = eves[j - begin] = sampler.TruePosition(static_cast<std::uint64_t>(todo[j]));
            out[j].scores.resize(fixed.size());
          }
          for (std::size_t k = 0; k < fixed.size(); ++k) {
            fixed[k].ScoreBatch(eves.data(), eves.size(), scores.data());
            for (std::size_t j = begin; j < end; ++j) out[j].scores[k] = scores[j - begin];
          }
        }
      } catch (...) {
        {
          std::lock_guard<std::mutex> lock(mu);
          if (!error) error = std::current_exception();
          stop = true;
        }
        wake.notify_one();
        return;
      }
      {
        std::lock_guard<std::mutex> lock(mu);
        finished_chunks.push_back(c);
        ++chunks_finished;
      }
      wake.notify_one();
    }
  };
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i) pool.emplace_back(worker);

  // The calling thread reports progress and hands finished trials to the
  // checkpoint writer, so neither needs to be thread-safe.
  std::int64_t done = 0;
  auto drain = [&] {
    std::vector<std::size_t> ready;
    {
      std::lock_guard<std::mutex> lock(mu);
      ready.swap(finished_chunks);
    }
    if (ready.empty()) return;
    std::vector<Trial> batch;
    for (std::size_t c : ready) {
      for (std::size_t j = c * chunk; j < std::min(todo.size(), (c + 1) * chunk); ++j) batch.push_back(out[j]);
    }
    done += static_cast<std::int64_t>(batch.size());
    if (on_batch) on_batch(batch);
    if (progress) progress(done, static_cast<std::int64_t>(todo.size()));
  };
  for (;;) {
    bool all_done;
    {
      // Woken by each finished chunk (a fixed sleep here once added up to
      // 50 ms to every run); the timeout only bounds a missed wake-up.
      std::unique_lock<std::mutex> lock(mu);
      wake.wait_for(lock, std::chrono::milliseconds(200), [&] {
        return error || chunks_finished == num_chunks || !finished_chunks.empty();
      });
      all_done = error || chunks_finished == num_chunks;
    }
    drain();
    if (all_done) break;
  }
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  drain();
  return out;
}

namespace {

// Linear interpolation between order statistics (Hyndman-Fan type 7, as
// numpy's default percentile). `v` sorted, non-empty.
double Percentile(const std::vector<double>& v, double p) {
  const double h = (static_cast<double>(v.size()) - 1.0) * p;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace

std::vector<PlannerStatistics> Summarize(const std::vector<std::string>& names, const std::vector<Trial>& trials,
                                         int num_slots) {
  std::vector<PlannerStatistics> out;
  for (std::size_t k = 0; k < names.size(); ++k) {
    PlannerStatistics s;
    s.name = names[k];
    std::vector<double> see, secrecy;
    double sum = 0.0;
    std::int64_t outage_slots = 0, outage_missions = 0;
    for (const Trial& t : trials) {  // index order: the sums are the same for any run
      const TrialScore& x = t.scores.at(k);
      if (!x.ok) {
        ++s.failed_trials;
        continue;
      }
      see.push_back(x.see_bit_per_hz_per_j);
      secrecy.push_back(x.secrecy_bit_per_hz);
      sum += x.see_bit_per_hz_per_j;
      outage_slots += x.outage_slots;
      if (x.secrecy_bit_per_hz == 0.0) ++outage_missions;
      if (s.worst_trial < 0 || x.see_bit_per_hz_per_j < s.worst_see) {
        s.worst_trial = t.index;
        s.worst_see = x.see_bit_per_hz_per_j;
        s.worst_eve_m = t.eve_m;
      }
    }
    s.trials = static_cast<std::int64_t>(see.size());
    if (s.trials == 0) {
      // Nothing to summarize: NaN (null in the JSON), never a fake 0.
      const double nan = std::nan("");
      s.mean_see = s.ci95_low_see = s.ci95_high_see = s.sd_see = nan;
      s.p5_see = s.p50_see = s.p95_see = s.p5_secrecy = s.p50_secrecy = s.p95_secrecy = nan;
      s.outage_slot_probability = s.outage_mission_probability = s.worst_see = nan;
    } else {
      const double n = static_cast<double>(s.trials);
      s.mean_see = sum / n;
      double ss = 0.0;
      for (double v : see) ss += (v - s.mean_see) * (v - s.mean_see);
      s.sd_see = s.trials > 1 ? std::sqrt(ss / (n - 1.0)) : 0.0;
      const double half = 1.959963984540054 * s.sd_see / std::sqrt(n);
      s.ci95_low_see = s.mean_see - half;
      s.ci95_high_see = s.mean_see + half;
      std::sort(see.begin(), see.end());
      std::sort(secrecy.begin(), secrecy.end());
      s.p5_see = Percentile(see, 0.05);
      s.p50_see = Percentile(see, 0.50);
      s.p95_see = Percentile(see, 0.95);
      s.p5_secrecy = Percentile(secrecy, 0.05);
      s.p50_secrecy = Percentile(secrecy, 0.50);
      s.p95_secrecy = Percentile(secrecy, 0.95);
      s.outage_slot_probability = static_cast<double>(outage_slots) / (n * num_slots);
      s.outage_mission_probability = static_cast<double>(outage_missions) / n;
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace uavsec
