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
option(UAVSEC_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; the fuzz preset)" OFF)
# The Python module (python/, docs/python.md): on when pybind11 is found;
# CI requires it (tools/setup.sh installs pybind11-dev).
option(UAVSEC_PYTHON "Build the Python module uavsec (pybind11; python/)" ON)
option(UAVSEC_REQUIRE_PYTHON "Fail the configuration when the Python module cannot be built" OFF)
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
if(UAVSEC_PYTHON)
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    find_package(pybind11 2.10 CONFIG)
  endif()
  if(NOT Python_FOUND OR NOT pybind11_FOUND)
    if(UAVSEC_REQUIRE_PYTHON)
      message(FATAL_ERROR "UAVSEC_REQUIRE_PYTHON is on but Python's headers or pybind11 were not found "
                          "(tools/setup.sh installs python3-dev and pybind11-dev)")
    endif()
    message(STATUS "Python headers or pybind11 not found: no Python module (tools/setup.sh installs them)")
    set(UAVSEC_PYTHON OFF)
  endif()
endif()
add_feature_info(UAVSEC_PYTHON UAVSEC_PYTHON "the Python module uavsec (pybind11)")
# OctoMap 1.9: targets `octomap` and `octomath` (no namespace).
find_package(octomap REQUIRED)
# Google Highway 1.0: SIMD with run-time dispatch and vector math (models/eve_batch).
find_package(hwy 1.0 REQUIRED)
find_package(PkgConfig REQUIRED)
# IPOPT 3.11 ships no CMake config. When MPI joins the link line it must come
# before IPOPT: the sequential MUMPS inside IPOPT exports fake MPI symbols.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# CSDP has neither CMake config nor pkg-config; its header is only ever
# included by planners/solvers/csdp_sdp.cpp (it declares untyped BLAS prototypes).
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

# One library per layer, linked one way only: tools -> drivers -> io -> sim
# -> planners -> models (docs/architecture.md). Each layer sees only its own
# headers and those of the layers below it: its include root (under
# build/layers/) holds links to its own folder's headers alone, so a header
# of a higher layer is not found and a reversed include fails to compile
# (tests/layering/ proves it for every arrow).
function(uavsec_layer_root layer)  # folders of the layer follow
  set(root "${CMAKE_BINARY_DIR}/layers/${layer}")
  file(REMOVE_RECURSE "${root}")
  foreach(folder IN LISTS ARGN)
    file(MAKE_DIRECTORY "${root}/${folder}")
    file(GLOB headers CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/${folder}/*.hpp")
    foreach(h IN LISTS headers)
      get_filename_component(name "${h}" NAME)
      file(CREATE_LINK "${h}" "${root}/${folder}/${name}" SYMBOLIC)
    endforeach()
  endforeach()
  set(UAVSEC_LAYER_ROOT "${root}" PARENT_SCOPE)
endfunction()

# Common settings of a layer library `target` with include root `root`.
function(uavsec_layer_library target root)
  add_library(uavsec::${target} ALIAS uavsec_${target})
  # Planner plugins (shared libraries) link the static layers.
  set_target_properties(uavsec_${target} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${target})
  target_include_directories(uavsec_${target} PUBLIC $<BUILD_INTERFACE:${root}> $<INSTALL_INTERFACE:include/uavsec>)
  # Nothing reads errno after a math call; without it sqrt inlines and the
  # worst-case search's hot path avoids a libm call per evaluation.
  target_compile_options(uavsec_${target} PRIVATE -fno-math-errno)
  target_link_libraries(uavsec_${target} PRIVATE $<BUILD_INTERFACE:uavsec_warnings>)
endfunction()

# models: the physics and the plan, no solver.
uavsec_layer_root(models models)
add_library(uavsec_models
  models/array_response.cpp
  models/channel.cpp
  models/link_factor_map.cpp
  models/energy.cpp
  models/environment.cpp
  models/eve_batch.cpp
  models/keep_out.cpp
  models/line_maximum.cpp
  models/nearest_name.cpp
  models/plan.cpp
  models/propulsion.cpp
  models/ray_memo.cpp
  models/rates.cpp
  models/rotation.cpp
  models/rotor_dynamics.cpp
  models/scenario.cpp
  models/see_bound.cpp
  models/slot_scorer.cpp
  models/validation.cpp
  models/worst_case.cpp
  models/worst_case_certificate.cpp
  models/world.cpp
)
uavsec_layer_library(models "${UAVSEC_LAYER_ROOT}")
target_compile_definitions(uavsec_models PUBLIC UAVSEC_VERSION="${PROJECT_VERSION}")
target_link_libraries(uavsec_models PUBLIC Eigen3::Eigen octomap octomath PRIVATE hwy::hwy hwy::hwy_contrib)
# Highway's dynamic dispatch re-includes eve_batch.cpp once per instruction
# set from its own header (HWY_TARGET_INCLUDE "eve_batch.cpp").
set_source_files_properties(models/eve_batch.cpp PROPERTIES COMPILE_OPTIONS "-iquote;${PROJECT_SOURCE_DIR}/models")

# planners: the planners, the AO loop and its blocks (ao/), and the one
# adapter per solver library (solvers/).
uavsec_layer_root(planners planners planners/ao planners/solvers)
add_library(uavsec_planners
  planners/detour_path.cpp
  planners/direct_path.cpp
  planners/planner.cpp
  planners/registry.cpp
  planners/straight_planner.cpp
  planners/ao/angle_block.cpp
  planners/ao/ao_planner.cpp
  planners/ao/beam_block.cpp
  planners/ao/beam_surrogate.cpp
  planners/ao/beam_transport.cpp
  planners/ao/objective.cpp
  planners/ao/robust_block.cpp
  planners/ao/trajectory_block.cpp
  planners/solvers/csdp_sdp.cpp
  planners/solvers/ipopt_nlp.cpp
  planners/solvers/solver_lock.cpp
)
uavsec_layer_library(planners "${UAVSEC_LAYER_ROOT}")
target_link_libraries(uavsec_planners PUBLIC uavsec_models PRIVATE PkgConfig::IPOPT ${CSDP_LIBRARY})
target_include_directories(uavsec_planners SYSTEM PRIVATE ${RANDOM123_INCLUDE_DIR})

# sim: the engine (flying a plan through the dynamics), the evaluator and
# the Monte Carlo trials.
uavsec_layer_root(sim sim)
add_library(uavsec_sim
  sim/engine.cpp
  sim/evaluator.cpp
  sim/eve_sampler.cpp
  sim/linked_libraries.cpp
  sim/monte_carlo.cpp
  sim/monte_carlo_summary.cpp
  sim/ode_integrator.cpp
  sim/spilled_sort.cpp
  sim/worker_processes.cpp
)
uavsec_layer_library(sim "${UAVSEC_LAYER_ROOT}")
# eve_sampler.hpp and linked_libraries.hpp expose Random123 and nlohmann_json types.
target_link_libraries(uavsec_sim PUBLIC uavsec_planners nlohmann_json::nlohmann_json
                      PRIVATE SUNDIALS::arkode SUNDIALS::nvecserial ${CMAKE_DL_LIBS})
target_include_directories(uavsec_sim SYSTEM PUBLIC $<BUILD_INTERFACE:${RANDOM123_INCLUDE_DIR}>)

# io: every file format (scenario YAML, plan CSV, maps, JSON reports, run
# folders, Monte Carlo checkpoints), written atomically.
uavsec_layer_root(io sim/io)
add_library(uavsec_io
  sim/io/atomic_file.cpp
  sim/io/map_io.cpp
  sim/io/monte_carlo_output.cpp
  sim/io/output_error.cpp
  sim/io/output_folder.cpp
  sim/io/plan_csv.cpp
  sim/io/report_json.cpp
  sim/io/run_output.cpp
  sim/io/scenario_settings.cpp
  sim/io/scenario_yaml.cpp
  sim/io/sweep_grid.cpp
  sim/io/sweep_output.cpp
)
uavsec_layer_library(io "${UAVSEC_LAYER_ROOT}")
target_link_libraries(uavsec_io PUBLIC uavsec_sim PRIVATE yaml-cpp)

# drivers: what a command runs (compare, the planner factory with plugins).
uavsec_layer_root(drivers sim/drivers)
add_library(uavsec_drivers
  sim/drivers/compare.cpp
  sim/drivers/memory_estimate.cpp
  sim/drivers/monte_carlo_driver.cpp
  sim/drivers/planner_factory.cpp
  sim/drivers/plugin_loader.cpp
  sim/drivers/sweep.cpp
)
uavsec_layer_library(drivers "${UAVSEC_LAYER_ROOT}")
target_link_libraries(uavsec_drivers PUBLIC uavsec_io PRIVATE ${CMAKE_DL_LIBS})

# Everything below the CLI, for plugins, tests and benchmarks.
add_library(uavsec_core INTERFACE)
add_library(uavsec::core ALIAS uavsec_core)
set_target_properties(uavsec_core PROPERTIES EXPORT_NAME core)
target_link_libraries(uavsec_core INTERFACE uavsec_drivers)

# The MPI adapter lives outside the core so that only the CLI links MPI; MPI
# must come before IPOPT on the link line (IPOPT's sequential MUMPS exports
# fake MPI symbols), hence MPI::MPI_CXX ahead of uavsec::core below.
add_library(uavsec_mpi STATIC sim/drivers/mpi_world.cpp)
target_link_libraries(uavsec_mpi PUBLIC uavsec_drivers PRIVATE uavsec_warnings)
if(UAVSEC_WITH_MPI)
  target_compile_definitions(uavsec_mpi PRIVATE UAVSEC_WITH_MPI)
  target_link_libraries(uavsec_mpi PRIVATE MPI::MPI_CXX)
endif()
# The CLI: main parses and dispatches, one file per command.
add_executable(uavsec
  tools/uavsec_main.cpp
  tools/cli_common.cpp
  tools/cmd_compare.cpp
  tools/cmd_eval.cpp
  tools/cmd_map.cpp
  tools/cmd_montecarlo.cpp
  tools/cmd_sweep.cpp
  tools/cmd_plan.cpp
  tools/cmd_run.cpp
  tools/cmd_scenario.cpp
  tools/report_table.cpp)
uavsec_layer_root(tools tools)
target_include_directories(uavsec PRIVATE "${UAVSEC_LAYER_ROOT}")
# compare draws its figures with the plotting tool of the source tree.
target_compile_definitions(uavsec PRIVATE UAVSEC_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot_compare.py")
target_link_libraries(uavsec PRIVATE $<$<BOOL:${UAVSEC_WITH_MPI}>:MPI::MPI_CXX> uavsec_mpi uavsec::core CLI11::CLI11
                      nlohmann_json::nlohmann_json uavsec_warnings)

install(TARGETS uavsec_models uavsec_planners uavsec_sim uavsec_io uavsec_drivers uavsec_core
        EXPORT uavsecTargets ARCHIVE DESTINATION lib)
install(TARGETS uavsec RUNTIME DESTINATION bin)
install(DIRECTORY models sim planners DESTINATION include/uavsec FILES_MATCHING PATTERN "*.hpp")
install(EXPORT uavsecTargets NAMESPACE uavsec:: DESTINATION lib/cmake/uavsec)
# find_package(uavsec) for out-of-tree plugins (docs/examples/plugin/).
include(CMakePackageConfigHelpers)
configure_package_config_file(tools/cmake/uavsecConfig.cmake.in "${PROJECT_BINARY_DIR}/uavsecConfig.cmake"
                              INSTALL_DESTINATION lib/cmake/uavsec)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/uavsecConfigVersion.cmake"
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/uavsecConfig.cmake" "${PROJECT_BINARY_DIR}/uavsecConfigVersion.cmake"
        DESTINATION lib/cmake/uavsec)

if(UAVSEC_PYTHON)
  add_subdirectory(python)
endif()

if(UAVSEC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(UAVSEC_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

feature_summary(WHAT ENABLED_FEATURES DISABLED_FEATURES)
