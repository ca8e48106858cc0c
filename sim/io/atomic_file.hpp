#pragma once
/// @file
/// Output files appear whole or not at all.

#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace uavsec {

/// Writes `content` to a temporary file next to `path`, flushes it, then
/// renames it over `path`, so a reader (or an interrupted run) never sees a
/// half-written file and an existing file is kept if anything fails.
/// @throws OutputError naming the path and the system error (a full disk,
///   an I/O error, a folder it may not write), or InputError when the path
///   does not exist (sim/io/output_error.hpp).
void WriteFileAtomically(const std::string& path, const std::string& content);

/// WriteFileAtomically for a file too large to hold in memory (a Monte
/// Carlo run's trials.csv): pieces are appended to the temporary as they
/// come, Commit() flushes, syncs and renames it over `path`. Destroyed
/// without Commit() (an error on the way), it removes the temporary and
/// leaves `path` as it was.
class AtomicFileWriter {
 public:
  /// @throws OutputError or InputError (as WriteFileAtomically) naming
  ///   `path` if the temporary cannot be created.
  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  /// @throws OutputError naming `path` and the system error (ENOSPC, EIO, ...).
  void Append(std::string_view piece);
  void Commit();

 private:
  std::string path_, tmp_;
  std::FILE* f_{nullptr};
  bool unnamed_{false};  ///< O_TMPFILE: nothing to remove, named at Commit()
};

/// Records `path` as written by this process without writing it (a file
/// continued in place, such as an appended checkpoint), for FilesWrittenSince.
void RecordFileWritten(const std::string& path);

/// Every path this process has written with WriteFileAtomically, in order
/// (thread-safe): how an output folder knows which files its run wrote
/// (sim/io/output_folder.hpp). `from` skips the first entries.
std::vector<std::string> FilesWrittenSince(std::size_t from);
/// The current number of entries (a mark for FilesWrittenSince).
std::size_t FilesWrittenCount();

}  // namespace uavsec
