#pragma once
/// @file
/// What the tests of file formats and their drivers share: a repository
/// file's text, and the message of the InputError a call must throw.

#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "sim/io/input_error.hpp"

namespace uavsec::testing {

/// The text of a file of the repository ("scenarios/paper.yaml").
inline std::string SourceText(const std::string& relative_path) {
  std::ifstream in(std::string(UAVSEC_SOURCE_DIR) + "/" + relative_path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// The InputError's message of `f` (fails the test if it throws none).
inline std::string InputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

}  // namespace uavsec::testing
