#pragma once
/// @file
/// The files of `uavsec sweep` (docs/outputs.md, "sweep"): its checkpoint,
/// sweep.csv, sweep.json and run-info.json, all made from the points'
/// results as text. A point's result is one line of JSON, its numbers exact:
///   {"index": i, "ceiling_bit_per_hz_per_j": c, "csv": "<compare.csv of the point>",
///    "planners": [{"name", "ok", "planning_time_s", "wall_time_s", "error"?, "mc"?}],
///    "files"?: [...]}
/// (sim/drivers/sweep.cpp makes it), so the files are the same bytes
/// whichever process made a point, and whether it came from a checkpoint.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/io/sweep_grid.hpp"

namespace uavsec {

/// A checkpoint as read: the finished points' results, by index.
struct SweepCheckpointContents {
  std::map<int, std::string> done;  ///< index -> result line
  std::uint64_t valid_bytes{0};     ///< up to the end of the last complete line (0: no file)
};

/// Reads the checkpoint at `path` (nothing if it does not exist) of the
/// sweep `description` (SweepDescription), as rank `rank` of `ranks` of a
/// sweep of `num_points`. A torn last line (a kill mid-write) is ignored.
/// @throws InputError for a file of another sweep, a malformed line, or a
///   point that is not this rank's (naming the line).
SweepCheckpointContents ReadSweepCheckpoint(const std::string& path, const std::string& description, int rank,
                                            int ranks, std::size_t num_points);

/// Appends finished points' results to a checkpoint: a header, the
/// description, then one line per point in the order they finish, each
/// synced to disk. A new file appears whole, with its first point.
class SweepCheckpointWriter {
 public:
  /// Continues `path` after its first `keep_bytes` bytes (ReadSweepCheckpoint's
  /// valid_bytes; the torn tail is cut off); with 0 the file is created at
  /// the first Append. An empty `path` writes nothing.
  /// @throws OutputError (a full disk, an I/O error; InputError for a
  ///   path that does not exist) naming the file and the system error.
  SweepCheckpointWriter(std::string path, const std::string& description, std::uint64_t keep_bytes);
  ~SweepCheckpointWriter();
  SweepCheckpointWriter(const SweepCheckpointWriter&) = delete;
  SweepCheckpointWriter& operator=(const SweepCheckpointWriter&) = delete;
  void Append(const std::string& line);

 private:
  [[noreturn]] void Fail(const char* operation, int err) const;
  std::string path_, header_;
  int fd_{-1};
};

/// sweep.csv: one row per point and planner: the varied keys, the point,
/// every compare.csv column but the timings, the ceiling, and the Monte
/// Carlo columns when they ran. `points`: the results in point order.
std::string SweepCsv(const std::vector<SweepAxis>& axes, const std::vector<std::string>& points);

/// sweep.json: the same numbers by point and planner, with the axes; `run`
/// (what the run was asked for: worst_case, certify, mc_samples, seed) is
/// merged into the top level.
std::string SweepJson(const std::vector<SweepAxis>& axes, const std::vector<std::string>& points,
                      const std::string& source, const nlohmann::json& run);

/// run-info.json: per point and planner the planning and wall times, and
/// the run's: they differ from run to run, so they are not in sweep.csv.
std::string SweepRunInfo(const std::vector<std::string>& points, double wall_time_s, int workers_per_rank, int ranks,
                         std::int64_t resumed_points);

}  // namespace uavsec
