#include "planners/planner.hpp"

#include <gtest/gtest.h>

namespace uavsec {
namespace {

// The texts users read in iterations.csv and compare.json are the ones the
// string statuses had before BlockStatus (docs/outputs.md).
TEST(BlockStatusTest, TextsAreTheDocumentedOnes) {
  EXPECT_EQ(BlockStatus{}.ToString(), "");
  EXPECT_EQ((BlockStatus{BlockOutcome::kAccepted, ""}).ToString(), "accepted");
  EXPECT_EQ((BlockStatus{BlockOutcome::kNoGain, ""}).ToString(), "no gain");
  EXPECT_EQ((BlockStatus{BlockOutcome::kSkipped, ""}).ToString(), "skipped");
  EXPECT_EQ(BlockStatus::Failed("Maximum_Iterations_Exceeded (its last accepted step kept)").ToString(),
            "failed: Maximum_Iterations_Exceeded (its last accepted step kept)");
  EXPECT_EQ((BlockStatus{BlockOutcome::kInTrajectoryBlock, ""}).ToString(), "in the trajectory block");
  EXPECT_EQ((BlockStatus{BlockOutcome::kNotRun, "safety net"}).ToString(), "not run (safety net)");
  EXPECT_EQ((BlockStatus{BlockOutcome::kReplaced, "direct"}).ToString(),
            "replaced by direct's optimum by the bound (higher worst case)");
  EXPECT_TRUE(BlockStatus::Failed("x").failed());
  EXPECT_FALSE((BlockStatus{BlockOutcome::kNoGain, ""}).failed());
}

}  // namespace
}  // namespace uavsec
