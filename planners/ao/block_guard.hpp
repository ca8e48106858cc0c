#pragma once
/// @file
/// How the AO loop runs a block: a block that fails as a solver fails (a
/// solver adapter's runtime error, a configuration the block cannot serve:
/// std::invalid_argument) is reported in its status and the loop keeps its
/// last accepted iterate; a violated invariant (any other std::logic_error,
/// "a bug, not an outcome") is never turned into a status: it propagates,
/// and the command exits 1 (docs/architecture.md, "Exit codes").

#include <stdexcept>
#include <string>

#include "planners/planner.hpp"

namespace uavsec {

/// Runs `block()`; on a failure of the first kind sets `status` to a
/// failure with the exception's message and returns false. Rethrows a bug.
template <class Block>
bool RunBlockGuarded(BlockStatus& status, Block&& block) {
  try {
    block();
    return true;
  } catch (const std::exception& e) {
    if (IsBug(e)) throw;
    status = BlockStatus::Failed(e.what());
  }
  return false;
}

}  // namespace uavsec
