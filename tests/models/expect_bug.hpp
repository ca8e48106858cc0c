#pragma once
// A caller's bug (a violated precondition) must throw std::logic_error, which
// the CLI reports as an internal error (exit 1), and never
// std::invalid_argument, which it reports as bad input (exit 2):
// docs/architecture.md, "Exit codes".
#include <stdexcept>

#include <gtest/gtest.h>

namespace uavsec::test_support {

template <class F>
void ExpectBug(F f) {
  try {
    f();
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    ADD_FAILURE() << "a bug read as bad input (exit 2): " << e.what();
  } catch (const std::logic_error&) {
  }
}

}  // namespace uavsec::test_support
