#include "sim/linked_libraries.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace uavsec {
namespace {

// Every file mapped into this process whose name starts with `prefix`,
// from the kernel's own list (/proc/self/maps), links resolved.
std::set<std::string> MappedFiles(const std::string& prefix) {
  std::ifstream maps("/proc/self/maps");
  std::set<std::string> out;
  std::string line;
  while (std::getline(maps, line)) {
    const auto slash = line.find('/');
    if (slash == std::string::npos) continue;
    const std::filesystem::path p(line.substr(slash));
    if (p.filename().string().rfind(prefix, 0) == 0) out.insert(std::filesystem::canonical(p).string());
  }
  return out;
}

TEST(LinkedLibrariesTest, NamesTheBlasAndLapackFilesTheKernelMapped) {
  // The core library links IPOPT and CSDP, which load BLAS and LAPACK.
  const LinearAlgebraLibraries libs = LoadedLinearAlgebraLibraries();
  ASSERT_FALSE(libs.blas.empty());
  ASSERT_FALSE(libs.lapack.empty());
  // The mapped file may be named libblas.so.3 or, with OpenBLAS, also its
  // libopenblasp-r*.so; the reported one is among the files mapped.
  std::set<std::string> blas = MappedFiles("libblas.so");
  std::set<std::string> lapack = MappedFiles("liblapack.so");
  EXPECT_EQ(blas.count(libs.blas), 1u) << libs.blas;
  EXPECT_EQ(lapack.count(libs.lapack), 1u) << libs.lapack;
  EXPECT_TRUE(std::filesystem::is_regular_file(libs.blas)) << libs.blas;
  EXPECT_TRUE(std::filesystem::path(libs.blas).is_absolute()) << libs.blas;
}

}  // namespace
}  // namespace uavsec
