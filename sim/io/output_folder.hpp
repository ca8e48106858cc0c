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
/// names the command and the files of the last complete run: those this
/// process wrote into the folder with WriteFileAtomically since the claim,
/// and those the caller names (the plotting tool's figures). Files the
/// manifest does not list (a user's notes, even one edited during the run)
/// are never removed, nor anything reached through a symbolic link, except
/// the temporaries `<file>.tmp.<pid>` of a uavsec process that is gone (a
/// kill between naming a finished file and renaming it leaves one): the
/// claim removes those.

#include <cstddef>
#include <string>
#include <vector>

namespace uavsec {

class OutputFolder {
 public:
  /// Claims `dir` for `command` (compare, montecarlo, run), before any work.
  /// @throws InputError if `dir` is not empty and not an earlier output of
  ///   `command` (unless `force`), or lies under a file; OutputError if it
  ///   cannot be created or written (read-only, full disk).
  static OutputFolder Claim(const std::string& command, const std::string& dir, bool force);

  /// The run is complete: removes the earlier run's files that this run did
  /// not write again (and folders left empty), then records this run's
  /// files. `also_written`: files under the folder (relative paths) written
  /// by another process, such as the plotting tool.
  void Finish(const std::vector<std::string>& also_written = {}) const;

  const std::string& dir() const { return dir_; }

  /// The manifest's file name.
  static constexpr const char* kManifest = ".uavsec-output.json";

 private:
  OutputFolder(std::string command, std::string dir, std::vector<std::string> previous, std::size_t written_mark)
      : command_(std::move(command)),
        dir_(std::move(dir)),
        previous_(std::move(previous)),
        written_mark_(written_mark) {}

  std::string command_;
  std::string dir_;
  std::vector<std::string> previous_;  // files of the earlier run, relative to dir_
  std::size_t written_mark_;           // FilesWrittenCount() at the claim
};

}  // namespace uavsec
