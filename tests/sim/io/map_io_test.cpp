#include "sim/io/map_io.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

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

// A map file counts too (fuzz_map_file found one whose leaves, coarsened
// by a changed byte, took minutes to fill): one occupied 8 m leaf, centred
// at (-100, -100, 4), at the scenario's 1 m is 8 x 8 x 8 = 512 voxels, so
// 512 x 56 B = 28 672 B of map. Estimated from the leaves before filling.
TEST(MapIoTest, AMapFileIsEstimatedBeforeItIsFilled) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("uavsec_coarse_" + std::to_string(::getpid()) + ".bt")).string();
  octomap::OcTree coarse(8.0);
  coarse.updateNode(octomap::point3d(-100.0f, -100.0f, 4.0f), true);
  ASSERT_TRUE(coarse.writeBinary(path));
  Scenario s = PaperScenario();
  s.environment.resolution_m = 1.0;
  s.environment.map_file = path;
  EXPECT_EQ(LoadWorld(s, 28672.0).environment()->occupied_voxels(), 512);
  try {
    (void)LoadWorld(s, 28671.0);
    FAIL() << "expected an InputError";
  } catch (const InputError& err) {
    const std::string msg = err.what();
    EXPECT_NE(msg.find("map file " + path + ": its occupied leaves (resolution 8 m) fill up to 512 voxels at "
                       "environment.resolution_m = 1 m"),
              std::string::npos)
        << msg;
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace uavsec
