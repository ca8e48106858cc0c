#pragma once
/// @file
/// An output folder holds exactly one run of one command. Each command that
/// writes a folder (compare, montecarlo, run) claims it first: a missing or
/// empty folder, or an earlier output of the same command, is taken; any
/// other non-empty folder is refused (bad input: the user's files would mix
/// with the run's) unless forced. When the run is done, the files of the
/// earlier run that this one did not write are removed, so no stale planner
/// folder or figure is left beside results that no longer list it.
///
/// The manifest `.uavsec-output.json` ({"command": ..., "files": [...]})
/// names the command and the files of the last complete run. A file counts
/// as this run's when it is new since the claim or was replaced (another
/// inode, as every atomic write makes), or changed in size or modification
/// time. Files the manifest does not list (a user's notes) are never
/// removed.

#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace uavsec {

class OutputFolder {
 public:
  /// Claims `dir` for `command` (compare, montecarlo, run), before any work.
  /// @throws InputError if `dir` is not empty and not an earlier output of
  ///   `command` (unless `force`), or cannot be created or written.
  static OutputFolder Claim(const std::string& command, const std::string& dir, bool force);

  /// The run is complete: removes the earlier run's files that this run did
  /// not rewrite (and folders left empty), then records this run's files.
  void Finish() const;

  const std::string& dir() const { return dir_; }

  /// The manifest's file name.
  static constexpr const char* kManifest = ".uavsec-output.json";

 private:
  // (inode, size, modification time in ns) of a file.
  using Stamp = std::tuple<std::uint64_t, std::int64_t, std::int64_t>;
  using Snapshot = std::map<std::string, Stamp>;
  OutputFolder(std::string command, std::string dir, std::vector<std::string> previous, Snapshot at_claim)
      : command_(std::move(command)),
        dir_(std::move(dir)),
        previous_(std::move(previous)),
        at_claim_(std::move(at_claim)) {}
  static Snapshot Files(const std::string& dir);

  std::string command_;
  std::string dir_;
  std::vector<std::string> previous_;  // files of the earlier run, relative to dir_
  Snapshot at_claim_;                  // every file in the folder when it was claimed
};

}  // namespace uavsec
