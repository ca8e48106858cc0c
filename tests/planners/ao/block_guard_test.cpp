#include "planners/ao/block_guard.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace uavsec {
namespace {

TEST(BlockGuardTest, ASolversFailureBecomesTheBlocksStatus) {
  BlockStatus status{BlockOutcome::kSkipped, ""};
  EXPECT_TRUE(RunBlockGuarded(status, [] {}));
  EXPECT_EQ(status.outcome, BlockOutcome::kSkipped);
  EXPECT_FALSE(RunBlockGuarded(status, [] { throw std::runtime_error("IPOPT: Restoration_Failed"); }));
  EXPECT_EQ(status, BlockStatus::Failed("IPOPT: Restoration_Failed"));
  // A configuration the block cannot serve is reported like a solver's failure.
  EXPECT_FALSE(RunBlockGuarded(status, [] { throw std::invalid_argument("no detour around the buildings"); }));
  EXPECT_EQ(status.ToString(), "failed: no detour around the buildings");
}

// Before block_guard.hpp the AO loop caught every std::exception, so the
// trajectory block's "surrogate is not tight" (a bug) became a "failed"
// status and the run exited 0.
TEST(BlockGuardTest, ABugIsNeverTurnedIntoAStatus) {
  BlockStatus status{BlockOutcome::kSkipped, ""};
  EXPECT_THROW(RunBlockGuarded(status, [] { throw std::logic_error("surrogate is not tight"); }), std::logic_error);
  EXPECT_EQ(status.outcome, BlockOutcome::kSkipped);
  EXPECT_THROW(RunBlockGuarded(status, [] { throw std::out_of_range("index 41 of 40"); }), std::out_of_range);
}

}  // namespace
}  // namespace uavsec
