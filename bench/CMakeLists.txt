find_package(benchmark REQUIRED)
add_executable(uavsec_bench evaluator_bench.cpp)
target_link_libraries(uavsec_bench PRIVATE uavsec::core benchmark::benchmark uavsec_warnings)
