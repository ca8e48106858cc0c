#pragma once
/// @file
/// Output files appear whole or not at all.

#include <string>

namespace uavsec {

/// Writes `content` to a temporary file next to `path`, flushes it, then
/// renames it over `path`, so a reader (or an interrupted run) never sees a
/// half-written file and an existing file is kept if anything fails.
/// @throws InputError (a std::runtime_error) naming the path and the
/// system error.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace uavsec
