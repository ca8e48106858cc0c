find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per layer keeps link time low on two cores.
add_executable(uavsec_tests
  models/array_response_test.cpp
  models/channel_test.cpp
  models/energy_test.cpp
  models/environment_test.cpp
  models/keep_out_test.cpp
  models/plan_test.cpp
  models/propulsion_test.cpp
  models/rates_test.cpp
  models/rotation_test.cpp
  models/rotor_dynamics_test.cpp
  models/scenario_test.cpp
  models/see_bound_test.cpp
  models/slot_scorer_test.cpp
  models/validation_test.cpp
  planners/angle_block_test.cpp
  planners/ao_planner_test.cpp
  planners/beam_block_test.cpp
  planners/csdp_sdp_test.cpp
  planners/detour_path_test.cpp
  planners/direct_path_test.cpp
  planners/ipopt_nlp_test.cpp
  planners/registry_test.cpp
  planners/trajectory_block_test.cpp
  sim/atomic_file_test.cpp
  sim/compare_test.cpp
  sim/engine_test.cpp
  sim/evaluator_test.cpp
  sim/eve_sampler_test.cpp
  sim/monte_carlo_test.cpp
  sim/ode_integrator_test.cpp
  sim/plan_csv_test.cpp
  sim/report_json_test.cpp
  sim/scenario_yaml_test.cpp
  sim/worst_case_test.cpp
)
target_link_libraries(uavsec_tests PRIVATE uavsec::core GTest::gtest_main nlohmann_json::nlohmann_json uavsec_warnings)
target_compile_definitions(uavsec_tests PRIVATE UAVSEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(uavsec_tests DISCOVERY_TIMEOUT 60)

# The example planner plugin of docs/planners.md, and a library that is not
# a plugin, for the CLI's --plugin tests.
add_library(uavsec_example_plugin MODULE planners/example_plugin.cpp)
target_link_libraries(uavsec_example_plugin PRIVATE uavsec::core uavsec_warnings)
add_library(uavsec_not_a_plugin MODULE planners/not_a_plugin.cpp)

add_subdirectory(tools)

# Cross-check against the independent Python implementation of the
# conventions (tests/reference/README.md): rates and energies to 1e-9
# relative, worst case to 1e-4 bit/s/Hz.
add_test(NAME reference.eval_matches_independent_implementation
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reference/check_eval.sh $<TARGET_FILE:uavsec>
                 ${PROJECT_SOURCE_DIR}/scenarios/paper.yaml ${CMAKE_CURRENT_BINARY_DIR}/reference_work)
set_tests_properties(reference.eval_matches_independent_implementation PROPERTIES TIMEOUT 600)
