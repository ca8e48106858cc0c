#include "sim/io/output_folder.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>  // getpid: the BLAS variants of a suite run concurrently

#include "sim/io/atomic_file.hpp"
#include "sim/io/input_error.hpp"

namespace uavsec {
namespace {
namespace fs = std::filesystem;

class OutputFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("uavsec_output_folder_test." + std::to_string(::getpid()) + "." +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void Write(const std::string& rel) {
    fs::create_directories((dir_ / rel).parent_path());
    WriteFileAtomically((dir_ / rel).string(), rel);
  }
  fs::path dir_;
};

TEST_F(OutputFolderTest, AFolderHoldsTheLastRunOnly) {
  const OutputFolder first = OutputFolder::Claim("compare", dir_.string(), false);
  Write("compare.csv");
  Write("a/plan.csv");
  Write("b/plan.csv");
  first.Finish();
  // The same command again: taken; what it does not write again goes.
  const OutputFolder second = OutputFolder::Claim("compare", dir_.string(), false);
  Write("compare.csv");
  Write("a/plan.csv");
  second.Finish();
  EXPECT_TRUE(fs::exists(dir_ / "compare.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "a/plan.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "b")) << "a stale planner folder was left";
}

TEST_F(OutputFolderTest, AForeignFolderIsRefusedUnlessForcedAndItsFilesAreKept) {
  Write("notes.txt");
  try {
    (void)OutputFolder::Claim("compare", dir_.string(), false);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is not empty and is not an earlier output of uavsec compare"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / OutputFolder::kManifest)) << "a refused claim wrote the manifest";
  const OutputFolder forced = OutputFolder::Claim("compare", dir_.string(), true);
  Write("compare.csv");
  forced.Finish();
  const OutputFolder again = OutputFolder::Claim("compare", dir_.string(), false);
  again.Finish();  // wrote nothing: only the earlier run's own file goes
  EXPECT_TRUE(fs::exists(dir_ / "notes.txt"));
  EXPECT_FALSE(fs::exists(dir_ / "compare.csv"));
}

TEST_F(OutputFolderTest, AnotherCommandsOutputIsRefusedAndReplacedWhenForced) {
  const OutputFolder mc = OutputFolder::Claim("montecarlo", dir_.string(), false);
  Write("montecarlo.json");
  mc.Finish();
  EXPECT_THROW((void)OutputFolder::Claim("run", dir_.string(), false), InputError);
  const OutputFolder run = OutputFolder::Claim("run", dir_.string(), true);
  Write("plan.csv");
  run.Finish();
  EXPECT_FALSE(fs::exists(dir_ / "montecarlo.json"));
  EXPECT_TRUE(fs::exists(dir_ / "plan.csv"));
}

TEST_F(OutputFolderTest, AUsersFileEditedDuringTheRunIsNeverTheRuns) {
  const OutputFolder first = OutputFolder::Claim("run", dir_.string(), false);
  Write("plan.csv");
  first.Finish();
  const OutputFolder second = OutputFolder::Claim("run", dir_.string(), true);
  std::ofstream(dir_ / "notes.txt") << "written by the user while the run ran\n";
  Write("plan.csv");
  second.Finish();
  const OutputFolder third = OutputFolder::Claim("run", dir_.string(), false);
  third.Finish();  // writes nothing: the earlier run's plan.csv goes, the notes stay
  EXPECT_TRUE(fs::exists(dir_ / "notes.txt"));
  EXPECT_FALSE(fs::exists(dir_ / "plan.csv"));
}

TEST_F(OutputFolderTest, NothingIsRemovedThroughASymbolicLink) {
  fs::create_directories(dir_ / "out");
  fs::create_directories(dir_ / "elsewhere");
  WriteFileAtomically((dir_ / "elsewhere" / "victim.txt").string(), "keep");
  fs::create_directory_symlink(dir_ / "elsewhere", dir_ / "out" / "link");
  WriteFileAtomically((dir_ / "out" / OutputFolder::kManifest).string(),
                      R"({"command": "run", "files": ["link/victim.txt"]})");
  OutputFolder::Claim("run", (dir_ / "out").string(), false).Finish();
  EXPECT_TRUE(fs::exists(dir_ / "elsewhere" / "victim.txt"));
  EXPECT_TRUE(fs::is_symlink(dir_ / "out" / "link"));
}

TEST_F(OutputFolderTest, AnInterruptedRunsFolderIsTakenByTheSameCommand) {
  const OutputFolder first = OutputFolder::Claim("montecarlo", dir_.string(), false);
  Write("montecarlo.checkpoint");  // killed here: no Finish
  EXPECT_NO_THROW((void)OutputFolder::Claim("montecarlo", dir_.string(), false));
}

TEST_F(OutputFolderTest, AManifestCannotRemoveFilesOutsideTheFolder) {
  fs::create_directories(dir_ / "out");
  const fs::path outside = dir_ / "outside.txt";
  WriteFileAtomically(outside.string(), "keep");
  WriteFileAtomically((dir_ / "out" / OutputFolder::kManifest).string(),
                      R"({"command": "run", "files": ["../outside.txt", ")" + outside.string() + R"("]})");
  const OutputFolder f = OutputFolder::Claim("run", (dir_ / "out").string(), false);
  f.Finish();
  EXPECT_TRUE(fs::exists(outside));
  WriteFileAtomically((dir_ / "out" / OutputFolder::kManifest).string(), "not json");
  EXPECT_THROW((void)OutputFolder::Claim("run", (dir_ / "out").string(), false), InputError);
}

}  // namespace
}  // namespace uavsec
