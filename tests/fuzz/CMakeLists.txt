# libFuzzer targets, one per input format (tests/fuzz/fuzz_targets.hpp), built
# by the `fuzz` preset (clang-16 with -fsanitize=fuzzer-no-link,address,undefined
# on every library, -fsanitize=fuzzer on these). Run one on its corpus:
#   ./build-fuzz/tests/fuzz/fuzz_scenario_yaml tests/fuzz/corpus/scenario_yaml -dict=tests/fuzz/scenario.dict
# tools/fuzz.sh runs them all for a fixed time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "UAVSEC_FUZZ needs clang (libFuzzer): use the fuzz preset (clang++-16)")
endif()
add_library(uavsec_fuzz_targets STATIC fuzz_targets.cpp)
target_link_libraries(uavsec_fuzz_targets PUBLIC uavsec::core)
target_include_directories(uavsec_fuzz_targets PUBLIC "${UAVSEC_LAYER_ROOT}")
foreach(target scenario_yaml plan_csv monte_carlo_checkpoint sweep_checkpoint map_file planner_options vary_and_set)
  string(REPLACE "_" ";" parts "${target}")
  set(fn "")
  foreach(part IN LISTS parts)
    string(SUBSTRING "${part}" 0 1 first)
    string(TOUPPER "${first}" first)
    string(SUBSTRING "${part}" 1 -1 rest)
    string(APPEND fn "${first}${rest}")
  endforeach()
  add_executable(fuzz_${target} fuzz_main.cpp)
  target_compile_definitions(fuzz_${target} PRIVATE UAVSEC_FUZZ_TARGET=${fn})
  target_link_libraries(fuzz_${target} PRIVATE uavsec_fuzz_targets)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
