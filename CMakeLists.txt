cmake_minimum_required(VERSION 3.25)
project(uavsec VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Mission simulator for secure UAV communications with a movable-antenna jammer")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(FeatureSummary)
option(UAVSEC_BUILD_TESTS "Build the GoogleTest suite" ON)
option(UAVSEC_BUILD_BENCHMARKS "Build the Google Benchmark targets (never run by the tests) and the study tools in bench/ (tools.robust_relaxation checks one)" ON)
option(UAVSEC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(UAVSEC_WITH_MPI "uavsec montecarlo across MPI ranks (when MPI is found)" ON)
# CI sets this: a machine without MPI must fail the build, not skip the MPI test.
option(UAVSEC_REQUIRE_MPI "Fail the configuration when MPI is not found" OFF)
# CI sets this too: the solver tests must run under both BLAS libraries
# Debian offers (tests/CMakeLists.txt), not only under those present.
option(UAVSEC_REQUIRE_BOTH_BLAS "Fail the configuration unless the reference BLAS and OpenBLAS are both installed" OFF)
add_feature_info(UAVSEC_BUILD_TESTS UAVSEC_BUILD_TESTS "unit and command-line tests")
add_feature_info(UAVSEC_BUILD_BENCHMARKS UAVSEC_BUILD_BENCHMARKS "Google Benchmark timings")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS arkode nvecserial)
if(UAVSEC_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(NOT MPI_CXX_FOUND)
    if(UAVSEC_REQUIRE_MPI)
      message(FATAL_ERROR "UAVSEC_REQUIRE_MPI is on but MPI was not found (tools/setup.sh installs libopenmpi-dev)")
    endif()
    message(STATUS "MPI not found: uavsec montecarlo runs in one process")
    set(UAVSEC_WITH_MPI OFF)
  endif()
endif()
add_feature_info(UAVSEC_WITH_MPI UAVSEC_WITH_MPI "montecarlo across MPI ranks (OpenMPI)")
# OctoMap 1.9: targets `octomap` and `octomath` (no namespace).
find_package(octomap REQUIRED)
find_package(PkgConfig REQUIRED)
# IPOPT 3.11 ships no CMake config. When MPI joins the link line it must come
# before IPOPT: the sequential MUMPS inside IPOPT exports fake MPI symbols.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# CSDP has neither CMake config nor pkg-config; its header is only ever
# included by planners/csdp_sdp.cpp (it declares untyped BLAS prototypes).
find_path(CSDP_INCLUDE_DIR csdp/declarations.h REQUIRED)
find_library(CSDP_LIBRARY sdp REQUIRED)
# Random123 (counter-based RNG, header-only): the same draws on every
# platform and thread count, unlike std::normal_distribution.
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

# Warnings for every project target, not for the dependencies' headers.
add_library(uavsec_warnings INTERFACE)
target_compile_options(uavsec_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${UAVSEC_WARNINGS_AS_ERRORS}>:-Werror>)
# GCC 12 at -O3 reports -Wrestrict inside libstdc++ for plain `"x" + std::string`
# (GCC bug 105651, fixed in 13); it is a false positive, not our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(uavsec_warnings INTERFACE -Wno-restrict)
endif()

add_library(uavsec_core
  models/array_response.cpp
  models/channel.cpp
  models/energy.cpp
  models/environment.cpp
  models/keep_out.cpp
  models/plan.cpp
  models/propulsion.cpp
  models/rates.cpp
  models/rotation.cpp
  models/rotor_dynamics.cpp
  models/scenario.cpp
  models/see_bound.cpp
  models/slot_scorer.cpp
  models/validation.cpp
  models/worst_case.cpp
  models/worst_case_certificate.cpp
  planners/angle_block.cpp
  planners/ao_planner.cpp
  planners/beam_block.cpp
  planners/beam_transport.cpp
  planners/csdp_sdp.cpp
  planners/detour_path.cpp
  planners/direct_path.cpp
  planners/ipopt_nlp.cpp
  planners/objective.cpp
  planners/planner.cpp
  planners/registry.cpp
  planners/robust_block.cpp
  planners/straight_planner.cpp
  planners/trajectory_block.cpp
  sim/atomic_file.cpp
  sim/compare.cpp
  sim/engine.cpp
  sim/evaluator.cpp
  sim/eve_sampler.cpp
  sim/linked_libraries.cpp
  sim/monte_carlo.cpp
  sim/monte_carlo_output.cpp
  sim/map_io.cpp
  sim/ode_integrator.cpp
  sim/plan_csv.cpp
  sim/planner_factory.cpp
  sim/plugin_loader.cpp
  sim/report_json.cpp
  sim/run_output.cpp
  sim/scenario_yaml.cpp
)
add_library(uavsec::core ALIAS uavsec_core)
# Planner plugins (shared libraries) may link the core library.
set_target_properties(uavsec_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(uavsec_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:include/uavsec>)
target_compile_definitions(uavsec_core PUBLIC UAVSEC_VERSION="${PROJECT_VERSION}")
# Nothing reads errno after a math call; without it sqrt inlines and the
# worst-case search's hot path avoids a libm call per evaluation.
target_compile_options(uavsec_core PRIVATE -fno-math-errno)
target_link_libraries(uavsec_core
  PUBLIC Eigen3::Eigen octomap octomath
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json SUNDIALS::arkode SUNDIALS::nvecserial
          PkgConfig::IPOPT ${CSDP_LIBRARY} ${CMAKE_DL_LIBS}
          $<BUILD_INTERFACE:uavsec_warnings>)
target_include_directories(uavsec_core SYSTEM PRIVATE ${RANDOM123_INCLUDE_DIR})

# The MPI adapter lives outside the core so that only the CLI links MPI; MPI
# must come before IPOPT on the link line (IPOPT's sequential MUMPS exports
# fake MPI symbols), hence MPI::MPI_CXX ahead of uavsec::core below.
add_library(uavsec_mpi STATIC sim/mpi_world.cpp)
target_link_libraries(uavsec_mpi PUBLIC uavsec::core PRIVATE uavsec_warnings)
if(UAVSEC_WITH_MPI)
  target_compile_definitions(uavsec_mpi PRIVATE UAVSEC_WITH_MPI)
  target_link_libraries(uavsec_mpi PRIVATE MPI::MPI_CXX)
endif()
add_executable(uavsec tools/uavsec_main.cpp tools/report_table.cpp)
# compare draws its figures with the plotting tool of the source tree.
target_compile_definitions(uavsec PRIVATE UAVSEC_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot_compare.py")
target_link_libraries(uavsec PRIVATE $<$<BOOL:${UAVSEC_WITH_MPI}>:MPI::MPI_CXX> uavsec_mpi uavsec::core CLI11::CLI11
                      nlohmann_json::nlohmann_json uavsec_warnings)

install(TARGETS uavsec_core EXPORT uavsecTargets ARCHIVE DESTINATION lib)
install(TARGETS uavsec RUNTIME DESTINATION bin)
install(DIRECTORY models sim planners DESTINATION include/uavsec FILES_MATCHING PATTERN "*.hpp")
install(EXPORT uavsecTargets NAMESPACE uavsec:: DESTINATION lib/cmake/uavsec)

if(UAVSEC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(UAVSEC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

feature_summary(WHAT ENABLED_FEATURES DISABLED_FEATURES)
