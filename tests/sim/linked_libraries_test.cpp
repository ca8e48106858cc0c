#include "sim/linked_libraries.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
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
  // The reported files are among those mapped (with OpenBLAS, its
  // libopenblasp-r*.so is mapped too, behind libblas.so.3).
  EXPECT_EQ(MappedFiles("libblas.so").count(libs.blas), 1u) << libs.blas;
  EXPECT_EQ(MappedFiles("liblapack.so").count(libs.lapack), 1u) << libs.lapack;
  EXPECT_TRUE(std::filesystem::is_regular_file(libs.blas)) << libs.blas;
  EXPECT_TRUE(std::filesystem::path(libs.blas).is_absolute()) << libs.blas;
}

TEST(LinkedLibrariesTest, ABlasVariantOfTheSuiteRunsWithThatBlasAlone) {
  // Set by tests/CMakeLists.txt for the refblas.* / openblas.* copies of the
  // solver tests, whose LD_LIBRARY_PATH starts with that BLAS's folder.
  const char* expected = std::getenv("UAVSEC_EXPECT_BLAS_DIR");
  if (expected == nullptr) GTEST_SKIP() << "not a BLAS variant of the suite";
  const std::string dir = std::string(expected) + "/";
  const LinearAlgebraLibraries libs = LoadedLinearAlgebraLibraries();
  EXPECT_EQ(libs.blas.rfind(dir, 0), 0u) << libs.blas << " is not in " << dir;
  // No second BLAS behind the selected one (e.g. OpenBLAS pulled in by
  // another library while the reference BLAS is selected).
  if (dir.find("openblas") == std::string::npos) {
    EXPECT_TRUE(MappedFiles("libopenblas").empty()) << *MappedFiles("libopenblas").begin();
  }
}

}  // namespace
}  // namespace uavsec
