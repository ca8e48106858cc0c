#include "planners/direct_path.hpp"

#include <gtest/gtest.h>

namespace uavsec {
namespace {

TEST(DirectPathTest, StraightLineAtConstantSpeed) {
  const Scenario s = PaperScenario();
  const Plan p = DirectPathPlan(s);
  ASSERT_EQ(p.num_slots(), 40);
  EXPECT_EQ(p.rows.front().q_m, s.mission.start_m);
  EXPECT_EQ(p.rows.back().q_m, s.mission.end_m);  // exactly, not to rounding
  for (int n = 1; n <= 40; ++n) {
    // 400 m in 40 s: 10 m per 1 s slot along +x.
    EXPECT_NEAR((p.rows[n].q_m - p.rows[n - 1].q_m).norm(), 10.0, 1e-12);
    EXPECT_DOUBLE_EQ(p.rows[n].q_m.y(), 0.0);
    EXPECT_DOUBLE_EQ(p.rows[n].t_s, n * 1.0);
    EXPECT_TRUE(p.rows[n].phi_rad.isZero(0));
    EXPECT_EQ(p.rows[n].w.size(), 16);
    EXPECT_TRUE(p.rows[n].w.isZero(0));
  }
}

TEST(DirectPathTest, RejectsInvalidScenario) {
  Scenario s = PaperScenario();
  s.mission.num_slots = 0;
  EXPECT_THROW(DirectPathPlan(s), std::invalid_argument);
}

}  // namespace
}  // namespace uavsec
