#pragma once
/// @file
/// A file the run cannot write because of the machine, not the command: a
/// full disk, an I/O error, a read-only or unwritable folder. The input was
/// fine and the run failed: the CLI prints the message and exits with
/// status 1. A path that does not exist, or names a folder where a file
/// should be, is the user's mistake and stays an InputError (status 2).

#include <stdexcept>
#include <string>

namespace uavsec {

class OutputError : public std::runtime_error {
 public:
  explicit OutputError(const std::string& message) : std::runtime_error(message) {}
};

/// Throws "cannot write <noun>'<path>': <operation>: <strerror(err)>" as an
/// InputError when `err` says the path itself is wrong (ENOENT, ENOTDIR,
/// EISDIR, ENAMETOOLONG, ELOOP), else as an OutputError. `noun` is empty or
/// ends in a space ("checkpoint ").
[[noreturn]] void ThrowCannotWrite(const std::string& path, const std::string& operation, int err,
                                   const std::string& noun = "");

/// True for the errno values that ThrowCannotWrite reports as InputError.
bool IsPathMistake(int err);

}  // namespace uavsec
