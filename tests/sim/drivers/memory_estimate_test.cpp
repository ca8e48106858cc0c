#include "sim/drivers/memory_estimate.hpp"

#include <cmath>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "models/slot_scorer.hpp"
#include "models/world.hpp"
#include "models/worst_case.hpp"
#include "sim/io/input_error.hpp"

namespace uavsec {
namespace {

// The estimate's grid is the grid the search builds. By hand for the paper
// scenario (eps = 50 m, H_J = 50 m, 4 x 4, a 4-antenna BS at (0, 0, 12.5)):
// the step is the smallest of eps / 8 = 6.25 m, H_J / (pi (3 + 3)) = 2.6526 m
// (the UAV array's phase rule) and d_BS / (pi 3) = 13.89 m (d_BS =
// hypot(12.5, |(150, 100)| - 50) = 130.9 m); cells of half a step, 1.3263 m;
// eps / cell = 37.7, so 38 cells plus a ring of 2 x 2 x 4 = 16: half = 54,
// side 109, 11 881 cells. With eps = 80 m and 8 x 8: step 50 / (14 pi) =
// 1.1368 m, 80 / 0.5684 = 140.7 -> 141 + 16 = 157, side 315, 99 225 cells.
// And the step is the one the search's constructor took.
TEST(MemoryEstimateTest, GridCellsAreTheSearchsGrid) {
  for (const auto& [radius_m, side, step_m, cells] :
       {std::tuple{50.0, 4, 2.6525823848649, 11881.0}, std::tuple{80.0, 8, 1.1368210220850, 99225.0}}) {
    Scenario s = PaperScenario();
    s.eve.radius_m = radius_m;
    s.jammer.nx = s.jammer.ny = side;
    EXPECT_EQ(WorstCaseSearch::GridCells(s), cells) << radius_m << " m, " << side;
    const SlotScorer scorer(MakeWorld(s));
    EXPECT_NEAR(WorstCaseSearch(scorer).grid_step_m(), step_m, 1e-12) << radius_m << " m, " << side;
  }
  Scenario none = PaperScenario();
  none.eve.radius_m = 0.0;
  EXPECT_EQ(WorstCaseSearch::GridCells(none), 0.0);
}

// With a built world the map part is its voxels: a 10 x 10 x 10 m box at
// 1 m fills 1 000 voxels (56 000 B), where the scenario's estimate counts
// 11 a side, 1 331 (MapIoTest).
TEST(MemoryEstimateTest, AWorldsMapIsItsVoxels) {
  Scenario s = PaperScenario();
  s.environment.resolution_m = 1.0;
  s.environment.boxes.push_back({{200.0, -80.0}, {210.0, -70.0}, 10.0});
  EXPECT_EQ(EstimateMemory(s, {}).map_bytes, 1331.0 * 56.0);
  EXPECT_EQ(EstimateMemory(MakeWorld(s), {}).map_bytes, 1000.0 * 56.0);
  EXPECT_EQ(EstimateMemory(MakeWorld(PaperScenario()), {}).map_bytes, 0.0);
}

// Each part by hand for the paper scenario (40 slots, 4 x 4 = 16 elements):
// one run 40 x (2 000 + 600 x 16) = 464 000 B; three kept plans
// 3 x 40 x (1 000 + 300 x 16) = 696 000 B; the trials' two prepared plans
// 2 x 40 x 16 x 16 = 20 480 B; the grid's cache and two workspaces
// 11 881 x (21 + 2 x 15) = 605 931 B; no map.
TEST(MemoryEstimateTest, PartsByHand) {
  const Scenario s = PaperScenario();
  const MemoryEstimate e =
      EstimateMemory(s, {.runs_at_once = 1, .plans_kept = 3, .worst_case_searches = 2, .trial_planners = 2});
  EXPECT_EQ(e.base_bytes, 24e6);
  EXPECT_EQ(e.runs_bytes, 464000.0);
  EXPECT_EQ(e.kept_bytes, 696000.0);
  EXPECT_EQ(e.trials_bytes, 20480.0);
  EXPECT_EQ(e.worst_case_bytes, 605931.0);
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
    CheckMemoryFits(EstimateMemory(s, one), one, "run", 8e9);
    FAIL() << "expected an InputError";
  } catch (const InputError& err) {
    const std::string msg = err.what();
    EXPECT_EQ(msg, "run: this run needs about 616 GB (planning, flying and evaluating 616 GB) of memory; 8 GB are "
                   "available: fewer slots (mission.num_slots), a smaller array (jammer.nx, jammer.ny), or a machine "
                   "with more memory");
  }
  const MemoryUse compare{.runs_at_once = 1, .plans_kept = 4, .worst_case_searches = 1};
  try {
    CheckMemoryFits(EstimateMemory(s, compare), compare, "compare", 8e9);
    FAIL() << "expected an InputError";
  } catch (const InputError& err) {
    const std::string msg = err.what();
    EXPECT_NE(msg.find("needs about 1.85 TB (planning, flying and evaluating 616 GB, finished plans 1.23 TB)"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("fewer --planners"), std::string::npos) << msg;
  }
  EXPECT_NO_THROW(CheckMemoryFits(EstimateMemory(s, one), one, "run", 700e9));
  EXPECT_NO_THROW(CheckMemoryFits(EstimateMemory(PaperScenario(), compare), compare, "compare", 100e6));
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
