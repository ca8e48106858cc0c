#pragma once
/// @file
/// Output files appear whole or not at all.

#include <cstddef>
#include <string>
#include <vector>

namespace uavsec {

/// Writes `content` to a temporary file next to `path`, flushes it, then
/// renames it over `path`, so a reader (or an interrupted run) never sees a
/// half-written file and an existing file is kept if anything fails.
/// @throws InputError (a std::runtime_error) naming the path and the
/// system error.
void WriteFileAtomically(const std::string& path, const std::string& content);

/// Every path this process has written with WriteFileAtomically, in order
/// (thread-safe): how an output folder knows which files its run wrote
/// (sim/io/output_folder.hpp). `from` skips the first entries.
std::vector<std::string> FilesWrittenSince(std::size_t from);
/// The current number of entries (a mark for FilesWrittenSince).
std::size_t FilesWrittenCount();

}  // namespace uavsec
