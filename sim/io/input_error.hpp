#pragma once
/// @file
/// The one exception type for bad user input (scenario, plan file, flags).
/// Its message names the file, line and column where known, and the rule
/// broken; the CLI prints it and exits with status 2.

#include <stdexcept>
#include <string>

namespace uavsec {

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace uavsec
