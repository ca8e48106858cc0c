find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per layer keeps link time low on two cores.
add_executable(uavsec_tests
  models/array_response_test.cpp
  models/channel_test.cpp
  models/energy_test.cpp
  models/plan_test.cpp
  models/propulsion_test.cpp
  models/rates_test.cpp
  models/rotation_test.cpp
  models/scenario_test.cpp
  planners/direct_path_test.cpp
  sim/evaluator_test.cpp
  sim/plan_csv_test.cpp
  sim/scenario_yaml_test.cpp
  sim/slot_scorer_test.cpp
  sim/worst_case_test.cpp
)
target_link_libraries(uavsec_tests PRIVATE uavsec::core GTest::gtest_main uavsec_warnings)
target_compile_definitions(uavsec_tests PRIVATE UAVSEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(uavsec_tests DISCOVERY_TIMEOUT 60)

add_subdirectory(tools)
