#pragma once
/// @file
/// `uavsec montecarlo` files (docs/outputs.md): trials.csv and
/// montecarlo.json (results only: no timings, hosts or dates, so two runs
/// compare byte for byte), run-info.json (those), and the checkpoint that
/// makes a run resumable.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sim/monte_carlo.hpp"

namespace uavsec {

/// What identifies a run's trials: a checkpoint written under one
/// description is refused under another. The sample count is not part of
/// it (trial i is the same for any count), so a run can be extended.
struct MonteCarloDescription {
  std::string scenario_fingerprint;  ///< ScenarioFingerprint of the resolved scenario
  std::string mode;           ///< "evaluate" or "replan"
  std::uint64_t seed{1};
  std::string distribution;   ///< "uniform" or "gaussian sigma_m=<v>"
  std::vector<std::string> planners;  ///< "name" or "name{key=value,...}" with options and plugin
};

/// trials.csv's header line, and one trial's row appended to `out` (both
/// with their newline): the file is written as the trials stream by.
std::string TrialsCsvHeader(const std::vector<std::string>& planners);
void AppendTrialsCsvRow(std::string& out, const Trial& t, bool replan);

/// montecarlo.json: the description (scenario by source name), per planner
/// statistics and the empirical CDF of its SEE (what see_cdf.png draws).
std::string MonteCarloJson(const MonteCarloDescription& d, const std::string& scenario_source, std::int64_t samples,
                           const std::vector<PlannerStatistics>& stats, int num_slots);

/// A checkpoint is append-only: the description's header, then one line per
/// trial of this process's share, in index order (a prefix of the share),
/// every number in exact (hexadecimal floating-point) form. A kill can only
/// leave a torn last line, which the reader ignores and the next writer cuts
/// off; the file never has to be held in memory or rewritten.
class CheckpointWriter {
 public:
  /// Continues `path` after its first `keep_bytes` bytes (ReadCheckpoint's
  /// valid_bytes); with 0, the file is created, with its header, at the
  /// first Flush() that has trials (by a rename: it appears whole).
  /// @throws OutputError (InputError for a path that does not exist)
  ///   naming the file and the system error.
  CheckpointWriter(std::string path, const MonteCarloDescription& d, std::uint64_t keep_bytes);
  ~CheckpointWriter();
  CheckpointWriter(const CheckpointWriter&) = delete;
  CheckpointWriter& operator=(const CheckpointWriter&) = delete;
  void Append(const Trial& t);  ///< buffered
  /// Writes what was appended and syncs it to disk.
  /// @throws OutputError (InputError for a path that does not exist)
  ///   naming the file and the system error.
  void Flush();
  std::size_t buffered_bytes() const { return buffer_.size(); }

 private:
  std::string path_, header_;
  std::string buffer_;
  int fd_{-1};
};

struct CheckpointContents {
  std::int64_t trials{0};         ///< complete trial lines
  std::uint64_t valid_bytes{0};   ///< up to the end of the last complete line (0: no file)
  bool torn_tail{false};          ///< an unterminated last line was ignored
};

/// Reads an existing checkpoint (nothing if `path` does not exist), handing
/// each trial to `sink` (if any) in file order.
/// @throws InputError if it was written under another description (naming
/// what differs) or is malformed.
CheckpointContents ReadCheckpoint(const std::string& path, const MonteCarloDescription& d,
                                  const std::function<void(Trial&&)>& sink);

/// The header lines and the trials as one string (tests write damaged files from it).
std::string CheckpointText(const MonteCarloDescription& d, const std::vector<Trial>& trials);

}  // namespace uavsec
