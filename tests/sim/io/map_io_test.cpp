#include "sim/io/map_io.hpp"

#include <gtest/gtest.h>

#include "sim/io/input_error.hpp"

namespace uavsec {
namespace {

// The estimate bounds the built map from above, and closely for solids many
// voxels wide: by hand, a 10 x 10 x 10 m box at 1 m has voxel centers
// 0.5 .. 9.5 (10 a side, 1000 voxels); the estimate counts floor(10/1) + 1 = 11
// a side (1331), a cylinder its bounding box.
TEST(MapIoTest, EstimatedVoxelsBoundTheBuiltMap) {
  EnvironmentParams e;
  e.resolution_m = 1.0;
  e.boxes.push_back({{0.0, 0.0}, {10.0, 10.0}, 10.0});
  EXPECT_EQ(e.EstimatedVoxels(), 1331.0);
  EXPECT_EQ(Environment(e, nullptr).occupied_voxels(), 1000);
  e.boxes.push_back({{20.0, 20.0}, {60.0, 45.0}, 30.0});
  e.cylinders.push_back({{100.0, 0.0}, 8.0, 20.0});
  e.resolution_m = 0.5;
  const double estimate = e.EstimatedVoxels();
  const long built = Environment(e, nullptr).occupied_voxels();
  EXPECT_GE(estimate, static_cast<double>(built));
  EXPECT_LE(estimate, 1.35 * static_cast<double>(built));  // boxes' +1 per axis, the cylinder's corners (4/pi)
}

// A map beyond the budget is refused before anything is built, with the
// estimate and what to change; LoadWorld does it against the memory available.
TEST(MapIoTest, AMapThatCannotFitIsRefusedUpFront) {
  EnvironmentParams e;
  e.resolution_m = 0.5;
  e.boxes.push_back({{-2000.0, -2000.0}, {2000.0, 2000.0}, 20.0});  // 8001^2 x 41 = 2.6e9 voxels, ~147 GB
  try {
    CheckMapFits(e, 1e9);
    FAIL() << "expected an InputError";
  } catch (const InputError& err) {
    const std::string msg = err.what();
    EXPECT_NE(msg.find("2.62e+09 voxels at resolution_m = 0.5 m, about 147 GB of map"), std::string::npos) << msg;
    EXPECT_NE(msg.find("raise environment.resolution_m"), std::string::npos) << msg;
  }
  EXPECT_NO_THROW(CheckMapFits(e, 200e9));
  Scenario s = PaperScenario();
  s.environment = e;
  // Refused, not built (building it would take the test's whole time limit).
  if (AvailableMemoryBytes() < 147e9) {
    EXPECT_THROW(LoadWorld(s), InputError);
  }
  EXPECT_GT(AvailableMemoryBytes(), 1e6);
}

}  // namespace
}  // namespace uavsec
