#include "sim/drivers/monte_carlo_driver.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "models/eve_batch.hpp"
#include "sim/io/atomic_file.hpp"
#include "sim/io/input_error.hpp"
#include "sim/linked_libraries.hpp"
#include "sim/monte_carlo_summary.hpp"

namespace uavsec {

MonteCarloOutcome RunMonteCarloJob(const MonteCarloJob& job, const MonteCarloRanks& ranks,
                                   const std::function<void()>& before_trials, const MonteCarloProgress& progress) {
  using namespace std::chrono;
  if (job.world == nullptr) throw std::logic_error("RunMonteCarloJob: no world");
  const bool root = ranks.rank == 0;
  if (ranks.size > 1 && (root ? !ranks.receive : !ranks.send)) {
    throw std::logic_error("RunMonteCarloJob: several ranks and no way to send or receive trials");
  }
  const auto wall_start = job.started.value_or(steady_clock::now());
  const MonteCarloOptions& o = job.options;
  o.Validate();
  const int num_planners = static_cast<int>(job.planners.size());
  // Each rank keeps its own checkpoint (its own share of the trials).
  const std::string checkpoint =
      job.checkpoint.empty() || ranks.size == 1
          ? job.checkpoint
          : job.checkpoint + ".rank" + std::to_string(ranks.rank) + "of" + std::to_string(ranks.size);
  const TrialRange share = TrialRange::Share(o.samples, ranks.rank, ranks.size);

  // The checkpoint holds a prefix of this rank's share, in order: checked
  // whole before anything runs (bad input must not cost a run), replayed
  // below. Trials past --samples (a shorter rerun) stay in the file.
  CheckpointContents kept;
  std::int64_t resumed = 0;
  if (!checkpoint.empty()) {
    kept = ReadCheckpoint(checkpoint, job.description, [&](Trial&& t) {
      if (resumed >= share.count) return;
      if (t.index != share.index(resumed)) {
        throw InputError("checkpoint " + checkpoint + ": line " + std::to_string(7 + resumed) + " holds trial " +
                         std::to_string(t.index) + " where trial " + std::to_string(share.index(resumed)) +
                         " belongs (trials are kept in order, without gaps; remove the file to start over)");
      }
      ++resumed;
    });
  }
  if (root && before_trials) before_trials();
  MonteCarloOutcome out;
  out.resumed_trials = static_cast<std::size_t>(resumed);

  std::vector<std::string> names;
  for (const MonteCarloPlanner& p : job.planners) names.push_back(p.name);
  const int num_slots = job.world->scenario().mission.num_slots;
  const bool replan = o.mode == MonteCarloOptions::Mode::kReplan;
  const std::filesystem::path dir(job.out_dir);

  // Rank 0: every rank's trials merged in index order into the statistics
  // and trials.csv (written to its temporary as it goes).
  std::optional<MonteCarloSummary> summary;
  std::optional<AtomicFileWriter> csv;
  std::string csv_buffer;
  std::vector<std::deque<Trial>> queue(static_cast<std::size_t>(ranks.size));  // arrived, not yet merged
  std::vector<std::int64_t> to_receive(static_cast<std::size_t>(ranks.size), 0);
  std::int64_t next_index = 0;
  std::int64_t since_poll = 0;
  auto last_poll = steady_clock::now();
  if (root) {
    summary.emplace(names, num_slots);
    if (job.write_trials_csv) {
      csv.emplace((dir / "trials.csv").string());
      csv_buffer = TrialsCsvHeader(names);
    }
    for (int r = 1; r < ranks.size; ++r) to_receive[r] = TrialRange::Share(o.samples, r, ranks.size).count;
  }
  auto receive = [&](int r, bool wait) {
    std::vector<Trial> block = ranks.receive(r, num_planners, wait);
    if (wait && block.empty()) throw std::runtime_error("rank " + std::to_string(r) + " sent an empty block of trials");
    if (static_cast<std::int64_t>(block.size()) > to_receive[r]) {
      throw std::runtime_error("rank " + std::to_string(r) + " sent more trials than its share");
    }
    to_receive[r] -= static_cast<std::int64_t>(block.size());
    for (Trial& t : block) queue[r].push_back(std::move(t));
  };
  // Merges what can be merged; with `all`, waits for the other ranks until
  // every trial is in. Rank 0 holds at most max_ahead trials of any rank
  // beyond what the merge has taken: past that it waits for the rank the
  // merge needs (a slower rank slows rank 0, whose memory stays bounded).
  const std::size_t kAhead = std::max<std::size_t>(ranks.max_ahead, 1);
  auto merge = [&](bool all) {
    // Looks for the other ranks' blocks every 1024 of its own trials, or
    // when 0.2 s have passed (replan trials are slow; the clock is read
    // every 16 evaluate trials only).
    ++since_poll;
    if (ranks.size > 1 &&
        (all || since_poll >= 1024 || ((replan || since_poll % 16 == 0) && steady_clock::now() - last_poll > milliseconds(200)))) {
      since_poll = 0;
      last_poll = steady_clock::now();
      for (int r = 1; r < ranks.size; ++r) {
        while (to_receive[r] > 0 && queue[r].size() < kAhead) {
          const std::size_t before = queue[r].size();
          receive(r, false);
          if (queue[r].size() == before) break;
        }
      }
    }
    while (next_index < o.samples) {
      const int r = static_cast<int>(next_index % ranks.size);
      if (queue[r].empty()) {
        if (!all && (r == 0 || queue[0].size() < kAhead)) return;
        if (r == 0 || to_receive[r] == 0) {
          throw std::logic_error("Monte Carlo merge: trial " + std::to_string(next_index) + " of rank " +
                                 std::to_string(r) + " never came");
        }
        receive(r, true);
      }
      Trial t = std::move(queue[r].front());
      queue[r].pop_front();
      if (t.index != next_index) {
        throw std::runtime_error("Monte Carlo merge: rank " + std::to_string(r) + " sent trial " +
                                 std::to_string(t.index) + " where trial " + std::to_string(next_index) + " belongs");
      }
      summary->Add(t);
      if (csv) {
        AppendTrialsCsvRow(csv_buffer, t, replan);
        if (csv_buffer.size() >= (std::size_t{1} << 20)) {
          csv->Append(csv_buffer);
          csv_buffer.clear();
        }
      }
      ++next_index;
    }
  };

  // Ranks > 0: blocks of trials to rank 0, when full or a second old.
  std::vector<Trial> block;
  auto last_send = steady_clock::now();
  auto send = [&] {
    if (block.empty()) return;
    ranks.send(block, num_planners);
    block.clear();
    last_send = steady_clock::now();
  };
  // This rank's trials in index order: the checkpoint's, then the new ones.
  auto take = [&](Trial&& t) {
    if (root) {
      queue[0].push_back(std::move(t));
      merge(false);
    } else {
      block.push_back(std::move(t));
      // The clock only every 16 trials (evaluate mode makes millions).
      if (block.size() >= 4096 || ((replan || block.size() % 16 == 0) && steady_clock::now() - last_send > seconds(1))) {
        send();
      }
    }
  };
  if (resumed > 0) {
    std::int64_t replayed = 0;
    ReadCheckpoint(checkpoint, job.description, [&](Trial&& t) {
      if (replayed++ < resumed) take(std::move(t));
    });
  }

  // The checkpoint grows by appending: what is buffered is written at most
  // every two seconds (or every 4 MiB), so a kill loses at most that much.
  std::optional<CheckpointWriter> writer;
  if (!checkpoint.empty()) writer.emplace(checkpoint, job.description, kept.valid_bytes);
  auto last_flush = steady_clock::now();
  std::int64_t since_clock = 0;
  std::vector<double> bound_see;
  try {
    RunTrials(
        *job.world, job.planners, o, TrialRange::Share(o.samples, ranks.rank, ranks.size, resumed),
        [&](Trial&& t) {
          if (writer) {
            writer->Append(t);
            if (writer->buffered_bytes() >= (std::size_t{4} << 20) ||
                ((replan || ++since_clock % 16 == 0) && steady_clock::now() - last_flush > seconds(2))) {
              writer->Flush();
              last_flush = steady_clock::now();
            }
          }
          take(std::move(t));
        },
        progress, &bound_see);
  } catch (...) {
    // The finished trials are still good: kept for the rerun, if the
    // checkpoint can take them (its own error would hide the first).
    if (writer) {
      try {
        writer->Flush();
      } catch (const std::exception&) {
      }
    }
    throw;
  }
  if (writer) writer->Flush();
  if (!root) {
    send();
    return out;
  }
  merge(true);

  out.stats = summary->Finish();
  for (std::size_t k = 0; k < out.stats.size(); ++k) {
    out.stats[k].bound_see = k < bound_see.size() ? bound_see[k] : std::nan("");
  }
  if (csv) {
    csv->Append(csv_buffer);
    csv->Commit();
  }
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
      {"trials_csv", job.write_trials_csv},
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
