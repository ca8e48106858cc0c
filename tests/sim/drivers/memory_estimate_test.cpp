#include "sim/drivers/memory_estimate.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "models/slot_scorer.hpp"
#include "models/world.hpp"
#include "models/worst_case.hpp"
#include "sim/io/input_error.hpp"

namespace uavsec {
namespace {

// The estimate's grid is the grid the search builds: the constructor's
// step (grid_step_m) at half-step cells, over the disk plus a ring of
// 2 x kCellsPerStep x kMaxStride = 16 cells a side.
TEST(MemoryEstimateTest, GridCellsAreTheSearchsGrid) {
  for (const auto& [radius_m, side] : {std::pair{50.0, 4}, std::pair{80.0, 8}, std::pair{20.0, 2}}) {
    Scenario s = PaperScenario();
    s.eve.radius_m = radius_m;
    s.jammer.nx = s.jammer.ny = side;
    const SlotScorer scorer(MakeWorld(s));
    const WorstCaseSearch search(scorer);
    const double cell_m = search.grid_step_m() / WorstCaseSearch::kCellsPerStep;
    const double half = std::ceil(radius_m / cell_m) + 16.0;
    EXPECT_EQ(WorstCaseSearch::GridCells(s), (2.0 * half + 1.0) * (2.0 * half + 1.0)) << radius_m << " m, " << side;
  }
  Scenario none = PaperScenario();
  none.eve.radius_m = 0.0;
  EXPECT_EQ(WorstCaseSearch::GridCells(none), 0.0);
}

// Each part by hand for the paper scenario (40 slots, 4 x 4 = 16 elements):
// one run 40 x (2 000 + 600 x 16) = 464 000 B; three kept plans
// 3 x 40 x (1 000 + 300 x 16) = 696 000 B; two trial threads of two planners
// 2 x 2 x 40 x 16 x 16 = 40 960 B; the grid's cache and two workspaces
// cells x (16 + 2 x 61); no map.
TEST(MemoryEstimateTest, PartsByHand) {
  const Scenario s = PaperScenario();
  const MemoryEstimate e = EstimateMemory(s, {.runs_at_once = 1, .plans_kept = 3, .worst_case_searches = 2,
                                              .trial_threads = 2, .trial_planners = 2});
  EXPECT_EQ(e.base_bytes, 24e6);
  EXPECT_EQ(e.runs_bytes, 464000.0);
  EXPECT_EQ(e.kept_bytes, 696000.0);
  EXPECT_EQ(e.trials_bytes, 40960.0);
  EXPECT_EQ(e.worst_case_bytes, WorstCaseSearch::GridCells(s) * (16.0 + 2.0 * 61.0));
  EXPECT_EQ(e.map_bytes, 0.0);
  EXPECT_EQ(e.total_bytes(), e.base_bytes + e.runs_bytes + e.kept_bytes + e.trials_bytes + e.worst_case_bytes);
  // The bound only: no grid.
  EXPECT_EQ(EstimateMemory(s, {.worst_case_searches = 0}).worst_case_bytes, 0.0);
}

// The largest mission the scenario rules allow (10^6 slots, 32 x 32) needs
// 10^6 x (2 000 + 600 x 1 024) B = 616 GB for one run: refused with the
// estimate, what is available and what to change; a budget above the
// estimate passes. A compare of five holds four finished plans besides:
// 4 x 10^6 x (1 000 + 300 x 1 024) B = 1.23 TB.
TEST(MemoryEstimateTest, ARunThatCannotFitIsRefusedWithTheEstimate) {
  Scenario s = PaperScenario();
  s.mission.num_slots = kMaxSlots;
  s.jammer.nx = s.jammer.ny = 32;
  const MemoryUse one{.runs_at_once = 1, .plans_kept = 0, .worst_case_searches = 0};
  try {
    CheckMemoryFits(s, one, "run", 8e9);
    FAIL() << "expected an InputError";
  } catch (const InputError& err) {
    const std::string msg = err.what();
    EXPECT_EQ(msg, "run: this run needs about 616 GB (planning, flying and evaluating 616 GB) of memory; 8 GB are "
                   "available: fewer slots (mission.num_slots), a smaller array (jammer.nx, jammer.ny), or a machine "
                   "with more memory");
  }
  const MemoryUse compare{.runs_at_once = 1, .plans_kept = 4, .worst_case_searches = 1};
  try {
    CheckMemoryFits(s, compare, "compare", 8e9);
    FAIL() << "expected an InputError";
  } catch (const InputError& err) {
    const std::string msg = err.what();
    EXPECT_NE(msg.find("needs about 1.85 TB (planning, flying and evaluating 616 GB, finished plans 1.23 TB)"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("fewer --planners"), std::string::npos) << msg;
  }
  EXPECT_NO_THROW(CheckMemoryFits(s, one, "run", 700e9));
  EXPECT_NO_THROW(CheckMemoryFits(PaperScenario(), compare, "compare", 100e6));
}

TEST(MemoryEstimateTest, FormatsBytes) {
  EXPECT_EQ(FormatBytes(33.5e6), "33.5 MB");
  EXPECT_EQ(FormatBytes(3.07e9), "3.07 GB");
  EXPECT_EQ(FormatBytes(616e12), "616 TB");
}

TEST(MemoryEstimateTest, NegativeCountsAreRefused) {
  EXPECT_THROW(EstimateMemory(PaperScenario(), {.runs_at_once = -1}), std::invalid_argument);
}

}  // namespace
}  // namespace uavsec
