find_package(benchmark REQUIRED)
add_executable(uavsec_bench ao_bench.cpp environment_bench.cpp evaluator_bench.cpp engine_bench.cpp monte_carlo_bench.cpp
               sweep_bench.cpp)
target_link_libraries(uavsec_bench PRIVATE uavsec::core benchmark::benchmark uavsec_warnings)
# BM_EvaluateWorstCaseUrban reads the committed urban scenario and plan.
target_compile_definitions(uavsec_bench PRIVATE UAVSEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(uavsec_worst_case_accuracy worst_case_accuracy.cpp)
target_link_libraries(uavsec_worst_case_accuracy PRIVATE uavsec::core uavsec_warnings)
add_executable(uavsec_worst_case_grid_check worst_case_grid_check.cpp)
target_link_libraries(uavsec_worst_case_grid_check PRIVATE uavsec::core uavsec_warnings)
add_executable(uavsec_outage_margin outage_margin.cpp)
target_link_libraries(uavsec_outage_margin PRIVATE uavsec::core uavsec_warnings)
add_executable(uavsec_robust_relaxation robust_relaxation.cpp)
target_link_libraries(uavsec_robust_relaxation PRIVATE uavsec::core uavsec_warnings)
