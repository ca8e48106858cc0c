// One libFuzzer target: UAVSEC_FUZZ_TARGET names the entry point of
// tests/fuzz/fuzz_targets.hpp (tests/fuzz/CMakeLists.txt builds one binary
// per target from this file).

#include <cstddef>
#include <cstdint>

#include "tests/fuzz/fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  uavsec::fuzz::UAVSEC_FUZZ_TARGET(data, size);
  return 0;
}
