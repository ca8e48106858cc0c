#include "sim/monte_carlo.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "models/eve_batch.hpp"
#include "models/rates.hpp"
#include "models/see_bound.hpp"
#include "models/slot_scorer.hpp"
#include "sim/engine.hpp"
#include "sim/worker_processes.hpp"

namespace uavsec {

struct PointScorer::Prepared {
  explicit Prepared(const World& w) : scorer(w) {}
  SlotScorer scorer;
  std::vector<SlotState> slots;
  // In a city: the link factors the BS and each slot's UAV have over the
  // eve's disk, proven per cell, so most trials cast no ray (the same
  // numbers: models/link_factor_map.hpp). Empty over open ground.
  std::optional<LinkFactorMap> bs_links;
  std::vector<LinkFactorMap> uav_links;
  std::vector<double> rate_user;
  double total_energy_j{0.0};
  double dt_s{1.0};
};

PointScorer::PointScorer(const World& world, const Plan& plan, bool link_maps) {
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
  if (const Environment* env = p->scorer.environment(); env != nullptr && link_maps) {
    // The disk and a metre around it, in 64 x 64 cells (~1.6 m for a 50 m
    // disk): measured on urban.yaml, 94 - 99.6 % of the disk is proven from
    // each slot's UAV and the BS, for 0.05 - 0.3 ms per map. Trials drawn
    // outside (a Gaussian's tail) take the ray.
    const Scenario& s = world.scenario();
    const Eigen::Vector2d center = s.eve.nominal_position_m.head<2>();
    const double half_m = s.eve.radius_m + 1.0;
    const double cell_m = 2.0 * half_m / 64.0;
    const Eigen::Vector3d& q_B = s.base_station.position_m;
    // The BS map is built once per run: its undecided cells keep their near
    // columns (link_factor_map.hpp), which its rays there test alone. (A BS
    // on the ground gets no map: its points take the rays.)
    if (q_B.z() > 0.0) p->bs_links.emplace(*env, q_B, center, half_m, cell_m, LinkFactorMap::Near::kEager);
    for (const SlotState& slot : p->slots) {
      // A UAV on or below the ground (no valid plan has one) gets an empty
      // map: its points take the ray.
      if (slot.q_J_m.allFinite() && slot.q_J_m.z() > 0.0) {
        p->uav_links.emplace_back(*env, slot.q_J_m, center, half_m, cell_m);
      } else {
        p->uav_links.emplace_back();
      }
    }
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
    EveSignalsBatch(p.scorer, x, y, m, signal_w, p.bs_links ? &*p.bs_links : nullptr);
    for (std::size_t k = 0; k < p.slots.size(); ++k) {
      JammingPowersBatch(p.scorer, p.slots[k], x, y, m, jam_w, p.uav_links.empty() ? nullptr : &p.uav_links[k]);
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

void AppendTrialDoubles(const Trial& t, std::vector<double>* out) {
  out->insert(out->end(), {static_cast<double>(t.index), t.eve_m.x(), t.eve_m.y(), t.estimate_m.x(), t.estimate_m.y()});
  for (const TrialScore& s : t.scores) {
    out->insert(out->end(),
                {s.ok ? 1.0 : 0.0, s.see_bit_per_hz_per_j, s.secrecy_bit_per_hz, static_cast<double>(s.outage_slots)});
  }
}

Trial TrialFromDoubles(const double* v, std::size_t num_planners) {
  Trial t;
  t.index = static_cast<std::int64_t>(v[0]);
  t.eve_m = {v[1], v[2]};
  t.estimate_m = {v[3], v[4]};
  for (std::size_t k = 0; k < num_planners; ++k) {
    const double* p = v + 5 + 4 * k;
    t.scores.push_back({p[0] == 1.0, p[1], p[2], static_cast<int>(p[3])});
  }
  return t;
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

// replan mode on several cores: one trial at a time in each of `count`
// forked workers (the planners' solvers are serialized within a process),
// handed to the sink in order. A trial that threw in a worker is run again
// here, so that its exception leaves with its own type (bad input stays bad
// input); the trials are deterministic, so it throws again.
template <typename RunTrial>
void RunInProcesses(int count, std::int64_t window, const TrialRange& range, std::size_t num_planners,
                    const RunTrial& run_trial, const TrialSink& sink, const MonteCarloProgress& progress) {
  // A job is a trial index (so that a dead worker's report names the trial).
  WorkerProcesses workers(count, [&](std::int64_t index) {
    std::vector<double> v;
    AppendTrialDoubles(run_trial(index), &v);
    return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
  }, "trial");
  std::int64_t next = 0, handed_on = 0;  // positions in the range
  std::map<std::int64_t, Trial> finished;  // by position
  auto feed = [&] {
    for (int w = 0; w < workers.size(); ++w) {
      if (!workers.busy(w) && next < range.count && next < handed_on + window) workers.Submit(w, range.index(next++));
    }
  };
  feed();
  while (handed_on < range.count) {
    const std::optional<WorkerProcesses::Done> d = workers.Wait(-1);
    if (!d) throw std::logic_error("RunTrials: no worker process busy with trials left");
    if (!d->ok) {
      (void)run_trial(d->job);
      throw std::runtime_error("trial " + std::to_string(d->job) + " failed in a worker process: " + d->bytes);
    }
    if (d->bytes.size() != TrialDoubles(num_planners) * sizeof(double)) {
      throw std::logic_error("RunTrials: a worker process sent " + std::to_string(d->bytes.size()) + " bytes");
    }
    std::vector<double> v(TrialDoubles(num_planners));
    std::memcpy(v.data(), d->bytes.data(), d->bytes.size());
    finished.emplace((d->job - range.first) / range.stride, TrialFromDoubles(v.data(), num_planners));
    const std::int64_t before = handed_on;
    for (auto it = finished.begin(); it != finished.end() && it->first == handed_on; it = finished.erase(it)) {
      sink(std::move(it->second));
      ++handed_on;
    }
    if (handed_on > before && progress) progress(handed_on, range.count);
    feed();
  }
}

}  // namespace

TrialRange TrialRange::Share(std::int64_t samples, int rank, int ranks, std::int64_t done) {
  if (ranks < 1 || rank < 0 || rank >= ranks || samples < 0 || done < 0) {
    throw std::invalid_argument("TrialRange::Share: rank " + std::to_string(rank) + " of " + std::to_string(ranks) +
                                ", samples " + std::to_string(samples) + ", done " + std::to_string(done));
  }
  const std::int64_t owned = rank < samples ? (samples - 1 - rank) / ranks + 1 : 0;
  return {rank + static_cast<std::int64_t>(ranks) * done, ranks, std::max<std::int64_t>(0, owned - done)};
}

void RunTrials(const World& world, const std::vector<MonteCarloPlanner>& planners, const MonteCarloOptions& options,
               const TrialRange& range, const TrialSink& sink, const MonteCarloProgress& progress,
               std::vector<double>* bound_see) {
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
        fixed.emplace_back(world, PlanWith(planners[k], world, &see),
                           options.samples >= PointScorer::kLinkMapsFromSamples);
      } catch (const PlanFailure& e) {
        // The engine's report of a failed plan: named. Anything else (bad
        // input from the planner's factory, a bug) leaves with its type,
        // so the CLI's exit code still says which it was.
        throw std::runtime_error("planner '" + planners[k].name + "' failed to plan: " + e.what());
      }
      if (bound_see) (*bound_see)[k] = see;
    }
  }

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
        t.scores.push_back(PointScorer(world, PlanWith(p, believed, nullptr), false).Score(t.eve_m));
      } catch (const PlanFailure&) {
        t.scores.push_back(TrialScore{});  // ok = false: recorded, not fatal
      }
    }
    return t;
  };

  // Chunks of trials handed out by an atomic counter; the calling thread
  // hands them to the sink in order. A worker does not start a chunk more
  // than `window` chunks past the oldest one not yet handed on, so at most
  // that many chunks are ever held, however many trials there are.
  const std::int64_t chunk = replan ? 1 : 512;
  const std::int64_t num_chunks = (range.count + chunk - 1) / chunk;
  int threads = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = static_cast<int>(std::max<std::int64_t>(1, std::min<std::int64_t>(threads, num_chunks)));
  // replan trials vary in time (a slow one must not stall the others), and are few.
  const std::int64_t window = replan ? 64 * threads : 4 * threads + 4;
  std::atomic<std::int64_t> next{0};
  std::mutex mu;
  std::condition_variable wake;     // to the calling thread: a chunk finished, or a worker failed
  std::condition_variable advance;  // to the workers: chunks were handed on, or stop
  std::map<std::int64_t, std::vector<Trial>> finished;  // by chunk, not yet handed on
  std::int64_t handed_on = 0;  // chunks [0, handed_on) are with the sink
  bool stop = false;
  std::exception_ptr error;
  auto fail = [&](std::exception_ptr e) {
    {
      std::lock_guard<std::mutex> lock(mu);
      if (!error) error = e;
      stop = true;
    }
    wake.notify_one();
    advance.notify_all();
  };
  auto worker = [&] {
    for (;;) {
      const std::int64_t c = next.fetch_add(1);
      if (c >= num_chunks) return;
      {
        std::unique_lock<std::mutex> lock(mu);
        advance.wait(lock, [&] { return stop || c < handed_on + window; });
        if (stop) return;
      }
      std::vector<Trial> out;
      try {
        const std::int64_t begin = c * chunk, end = std::min(range.count, (c + 1) * chunk);
        out.resize(static_cast<std::size_t>(end - begin));
        if (replan) {
          for (std::int64_t j = begin; j < end; ++j) out[j - begin] = run_trial(range.index(j));
        } else {
          // evaluate mode: the chunk's points through each plan together.
          std::vector<Eigen::Vector2d> eves(out.size());
          std::vector<TrialScore> scores(out.size());
          for (std::size_t j = 0; j < out.size(); ++j) {
            Trial& t = out[j];
            t.index = range.index(begin + static_cast<std::int64_t>(j));
            t.eve_m = eves[j] = sampler.TruePosition(static_cast<std::uint64_t>(t.index));
            t.scores.resize(fixed.size());
          }
          for (std::size_t k = 0; k < fixed.size(); ++k) {
            fixed[k].ScoreBatch(eves.data(), eves.size(), scores.data());
            for (std::size_t j = 0; j < out.size(); ++j) out[j].scores[k] = scores[j];
          }
        }
        std::lock_guard<std::mutex> lock(mu);
        finished.emplace(c, std::move(out));
      } catch (...) {
        fail(std::current_exception());
        return;
      }
      wake.notify_one();
    }
  };
  if (replan && threads > 1) {
    RunInProcesses(threads, window, range, planners.size(), run_trial, sink, progress);
    return;
  }
  std::vector<std::thread> pool;
  for (int i = 0; i < threads && num_chunks > 0; ++i) pool.emplace_back(worker);

  // The calling thread reports progress and feeds the sink, so neither
  // needs to be thread-safe.
  std::int64_t done = 0;
  try {
    while (handed_on < num_chunks) {
      std::vector<std::vector<Trial>> ready;
      {
        // Woken by each finished chunk (a fixed sleep here once added up to
        // 50 ms to every run); the timeout only bounds a missed wake-up.
        std::unique_lock<std::mutex> lock(mu);
        wake.wait_for(lock, std::chrono::milliseconds(200),
                      [&] { return error || (!finished.empty() && finished.begin()->first == handed_on); });
        if (error) break;
        std::int64_t c = handed_on;
        for (auto it = finished.begin(); it != finished.end() && it->first == c; it = finished.erase(it), ++c) {
          ready.push_back(std::move(it->second));
        }
      }
      for (std::vector<Trial>& batch : ready) {
        done += static_cast<std::int64_t>(batch.size());
        for (Trial& t : batch) sink(std::move(t));
        {
          std::lock_guard<std::mutex> lock(mu);
          ++handed_on;
        }
        advance.notify_all();
      }
      if (!ready.empty() && progress) progress(done, range.count);
    }
  } catch (...) {
    fail(std::current_exception());
  }
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  if (num_chunks == 0 && progress) progress(0, 0);
}

std::vector<Trial> CollectTrials(const World& world, const std::vector<MonteCarloPlanner>& planners,
                                 const MonteCarloOptions& options, std::vector<double>* bound_see,
                                 const TrialRange* range) {
  std::vector<Trial> out;
  RunTrials(world, planners, options, range ? *range : TrialRange::Share(options.samples),
            [&](Trial&& t) { out.push_back(std::move(t)); }, {}, bound_see);
  return out;
}

}  // namespace uavsec
