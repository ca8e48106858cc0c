#include "sim/io/atomic_file.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <unistd.h>  // getpid: the BLAS variants of a suite run concurrently

namespace uavsec {
namespace {

std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

TEST(AtomicFileTest, ReplacesWholeAndLeavesNoTemporary) {
  const auto dir = std::filesystem::temp_directory_path() / ("uavsec_atomic_file_test." + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto path = dir / "out.json";
  WriteFileAtomically(path.string(), "first\n");
  WriteFileAtomically(path.string(), "second\n");
  EXPECT_EQ(Read(path), "second\n");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFileTest, FailureNamesThePathAndKeepsTheOldFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("uavsec_atomic_file_test2." + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "target_is_a_directory");
  // rename() over a non-empty directory fails: the error names the path.
  std::ofstream(dir / "target_is_a_directory" / "keep") << "x";
  try {
    WriteFileAtomically((dir / "target_is_a_directory").string(), "data");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("target_is_a_directory"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Read(dir / "target_is_a_directory" / "keep"), "x");
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 1);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace uavsec
