// Every committed fuzz input (the seed corpora and the inputs that once
// crashed, tests/fuzz/corpus/<target>/) replayed through its target in the
// normal suite: a crash fixed stays fixed (issue 17).

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/fuzz/fuzz_targets.hpp"

namespace uavsec::fuzz {
namespace {

TEST(FuzzRegressions, EveryCommittedInputRunsCleanly) {
  const std::filesystem::path root = std::filesystem::path(UAVSEC_SOURCE_DIR) / "tests" / "fuzz" / "corpus";
  int files = 0;
  for (const Target& t : Targets()) {
    const std::filesystem::path dir = root / t.name;
    ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir << ": every target has a committed corpus";
    int here = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (!entry.is_regular_file()) continue;
      std::ifstream in(entry.path(), std::ios::binary);
      const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      SCOPED_TRACE(entry.path().string());
      t.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());  // aborts on a broken property
      ++here;
    }
    EXPECT_GT(here, 0) << dir << " is empty";
    files += here;
  }
  EXPECT_GT(files, 0);
}

}  // namespace
}  // namespace uavsec::fuzz
