# libFuzzer targets, one per input format (tests/fuzz/fuzz_targets.hpp), built
# by the `fuzz` preset (clang-16 with -fsanitize=fuzzer-no-link,address,undefined
# on every library, -fsanitize=fuzzer on these) and by the `asan` preset (the
# parsers alone with fuzzer coverage, below). Run one on its corpus:
#   ./build-fuzz/tests/fuzz/fuzz_scenario_yaml tests/fuzz/corpus/scenario_yaml -dict=tests/fuzz/scenario.dict
# tools/fuzz.sh runs them all for a fixed time.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "UAVSEC_FUZZ needs clang (libFuzzer): use the fuzz preset (clang++-16)")
endif()
add_library(uavsec_fuzz_targets STATIC fuzz_targets.cpp)
# The asan preset builds these harnesses too (tools/test.sh's short runs),
# but without fuzzer coverage on every library: its comparison callbacks
# took 15 % of an asan run of the planners (perf; docs/reliability.md).
# There only the code the harnesses parse with is instrumented: the io
# layer, and the scenario, plan, map, option and --vary parsing below it.
# (Not in the fuzz-coverage preset, which measures by source-based coverage.)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address" AND NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  target_compile_options(uavsec_io PRIVATE -fsanitize=fuzzer-no-link)
  target_compile_options(uavsec_fuzz_targets PRIVATE -fsanitize=fuzzer-no-link)
  set(parsers models/environment.cpp models/nearest_name.cpp models/plan.cpp models/scenario.cpp
              models/validation.cpp models/world.cpp planners/planner.cpp planners/registry.cpp
              planners/ao/ao_planner.cpp sim/drivers/sweep.cpp)
  list(TRANSFORM parsers PREPEND "${PROJECT_SOURCE_DIR}/")
  set_source_files_properties(${parsers} DIRECTORY "${PROJECT_SOURCE_DIR}"
                              PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()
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
