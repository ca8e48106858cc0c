find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per layer keeps link time low on two cores.
add_executable(uavsec_tests
  models/array_response_test.cpp
  models/channel_test.cpp
  models/link_factor_map_test.cpp
  models/energy_test.cpp
  models/environment_test.cpp
  models/eve_batch_test.cpp
  models/keep_out_test.cpp
  models/line_maximum_test.cpp
  models/plan_test.cpp
  models/propulsion_test.cpp
  models/ray_memo_test.cpp
  models/rates_test.cpp
  models/rotation_test.cpp
  models/rotor_dynamics_test.cpp
  models/scenario_test.cpp
  models/see_bound_test.cpp
  models/slot_scorer_test.cpp
  models/validation_test.cpp
  models/worst_case_test.cpp
  models/worst_case_certificate_test.cpp
  models/nearest_name_test.cpp
  models/world_test.cpp
  planners/ao/angle_block_test.cpp
  planners/ao/ao_planner_test.cpp
  planners/ao/beam_block_test.cpp
  planners/ao/beam_surrogate_test.cpp
  planners/ao/beam_transport_test.cpp
  planners/ao/block_guard_test.cpp
  planners/solvers/csdp_sdp_test.cpp
  planners/detour_path_test.cpp
  planners/direct_path_test.cpp
  planners/planner_test.cpp
  planners/solvers/ipopt_nlp_test.cpp
  planners/solvers/solver_lock_test.cpp
  planners/ao/objective_test.cpp
  planners/registry_test.cpp
  planners/ao/robust_block_test.cpp
  planners/ao/trajectory_block_test.cpp
  sim/io/atomic_file_test.cpp
  sim/io/output_error_test.cpp
  sim/drivers/compare_test.cpp
  sim/drivers/memory_estimate_test.cpp
  sim/drivers/monte_carlo_driver_test.cpp
  sim/drivers/sweep_test.cpp
  sim/engine_test.cpp
  sim/evaluator_test.cpp
  sim/eve_sampler_test.cpp
  sim/linked_libraries_test.cpp
  sim/monte_carlo_test.cpp
  sim/monte_carlo_summary_test.cpp
  sim/ode_integrator_test.cpp
  sim/spilled_sort_test.cpp
  sim/worker_processes_test.cpp
  sim/io/map_io_test.cpp
  sim/io/output_folder_test.cpp
  sim/io/plan_csv_test.cpp
  sim/io/report_json_test.cpp
  sim/io/scenario_settings_test.cpp
  sim/io/scenario_yaml_test.cpp
  sim/io/sweep_grid_test.cpp
  fuzz/fuzz_regressions_test.cpp
  fuzz/fuzz_targets.cpp
)
# hwy: eve_batch_test runs every instruction set Highway compiled (SetSupportedTargetsForTest).
target_link_libraries(uavsec_tests PRIVATE uavsec::core GTest::gtest_main nlohmann_json::nlohmann_json uavsec_warnings hwy::hwy)
# The tests' shared helpers (tests/models/eve_disk_helpers.hpp, ...).
uavsec_layer_root(tests tests/models tests/planners tests/fuzz tests/sim/io)
target_include_directories(uavsec_tests PRIVATE "${UAVSEC_LAYER_ROOT}")
target_compile_definitions(uavsec_tests PRIVATE UAVSEC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# --- BLAS variants -----------------------------------------------------------
# IPOPT (MUMPS) and CSDP load libblas.so.3 / liblapack.so.3, which Debian
# resolves to whichever library the system's alternative selects (the
# reference BLAS, OpenBLAS, ...). Different libraries round differently and
# the plans move in their last digits, so every test that runs a solver runs
# once under each BLAS Debian offers, selected for that test alone by putting
# the library's own folder first on LD_LIBRARY_PATH, whatever the system's
# default is. A fixture per BLAS first checks that the loader really picks it.
set(_lib "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}")
set(UAVSEC_BLAS_VARIANTS "")
# A variant V found in BLAS_DIR / LAPACK_DIR: UAVSEC_BLAS_<V>_BLAS_DIR,
# _LAPACK_DIR, _DIRS (both, for LD_LIBRARY_PATH) and _LABEL.
macro(uavsec_blas_variant v blas_dir lapack_dir label)
  if(EXISTS "${blas_dir}/libblas.so.3" AND EXISTS "${lapack_dir}/liblapack.so.3")
    list(APPEND UAVSEC_BLAS_VARIANTS ${v})
    set(UAVSEC_BLAS_${v}_BLAS_DIR "${blas_dir}")
    set(UAVSEC_BLAS_${v}_LAPACK_DIR "${lapack_dir}")
    set(UAVSEC_BLAS_${v}_DIRS "${blas_dir}:${lapack_dir}")
    set(UAVSEC_BLAS_${v}_LABEL ${label})
  endif()
endmacro()
uavsec_blas_variant(refblas "${_lib}/blas" "${_lib}/lapack" blas-reference)
uavsec_blas_variant(openblas "${_lib}/openblas-pthread" "${_lib}/openblas-pthread" blas-openblas)
list(LENGTH UAVSEC_BLAS_VARIANTS _n_blas)
if(UAVSEC_REQUIRE_BOTH_BLAS AND NOT _n_blas EQUAL 2)
  message(FATAL_ERROR "UAVSEC_REQUIRE_BOTH_BLAS is on but found only [${UAVSEC_BLAS_VARIANTS}] of [refblas openblas] "
                      "in ${_lib}/{blas,lapack,openblas-pthread} (tools/setup.sh installs libblas3, liblapack3 and "
                      "libopenblas0-pthread)")
endif()
if(_n_blas EQUAL 0)
  message(WARNING "neither the reference BLAS nor OpenBLAS found in ${_lib}: the solver tests run once, "
                  "under whatever libblas.so.3 the system provides")
elseif(_n_blas EQUAL 1)
  message(WARNING "only ${UAVSEC_BLAS_VARIANTS} of [refblas openblas] found in ${_lib}: the solver tests run under "
                  "that BLAS alone (tools/setup.sh installs both)")
endif()
foreach(v IN LISTS UAVSEC_BLAS_VARIANTS)
  add_test(NAME ${v}.selected
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/cli_test.sh $<TARGET_FILE:uavsec> ${PROJECT_SOURCE_DIR} blas_selected)
  set_tests_properties(${v}.selected PROPERTIES
    ENVIRONMENT "UAVSEC_EXPECT_BLAS_DIR=${UAVSEC_BLAS_${v}_BLAS_DIR};UAVSEC_EXPECT_LAPACK_DIR=${UAVSEC_BLAS_${v}_LAPACK_DIR}"
    ENVIRONMENT_MODIFICATION "LD_LIBRARY_PATH=path_list_prepend:${UAVSEC_BLAS_${v}_DIRS}"
    FIXTURES_SETUP ${v} LABELS ${UAVSEC_BLAS_${v}_LABEL})
endforeach()

# The suites that call IPOPT or CSDP, directly or through a planner, and
# LinkedLibrariesTest, which checks in each variant that the test process
# really loaded that variant's BLAS (UAVSEC_EXPECT_BLAS_DIR).
set(UAVSEC_SOLVER_SUITES
    AoPlannerTest AoPlannerCityTest PaperAo BeamBlock BeamSurrogate CsdpSdp IpoptNlp ObjectiveTest RobustBlock TrajectoryBlock CompareTest
    MonteCarloTest SweepTest
    LinkedLibrariesTest)
list(TRANSFORM UAVSEC_SOLVER_SUITES APPEND ".*" OUTPUT_VARIABLE _suites)
list(JOIN _suites ":" _solver_filter)
if(_n_blas EQUAL 0)
  gtest_discover_tests(uavsec_tests DISCOVERY_TIMEOUT 60)
else()
  gtest_discover_tests(uavsec_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${_solver_filter}")
  foreach(v IN LISTS UAVSEC_BLAS_VARIANTS)
    gtest_discover_tests(uavsec_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${_solver_filter}" TEST_PREFIX "${v}."
      PROPERTIES ENVIRONMENT_MODIFICATION "LD_LIBRARY_PATH=path_list_prepend:${UAVSEC_BLAS_${v}_DIRS}"
                 ENVIRONMENT "UAVSEC_EXPECT_BLAS_DIR=${UAVSEC_BLAS_${v}_BLAS_DIR}"
                 FIXTURES_REQUIRED ${v} LABELS ${UAVSEC_BLAS_${v}_LABEL})
  endforeach()
endif()

# The example planner plugin of docs/planners.md, and a library that is not
# a plugin, for the CLI's --plugin tests.
add_library(uavsec_example_plugin MODULE planners/example_plugin.cpp)
target_link_libraries(uavsec_example_plugin PRIVATE uavsec::core uavsec_warnings)
add_library(uavsec_not_a_plugin MODULE planners/not_a_plugin.cpp)

# In a build with AddressSanitizer, the MPI tests keep Open MPI's components
# loaded to the end (tests/sanitizers/keep_libraries_loaded.cpp).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  set(UAVSEC_ADDRESS_SANITIZER ON)
  add_library(uavsec_keep_libraries_loaded MODULE sanitizers/keep_libraries_loaded.cpp)
  target_compile_options(uavsec_keep_libraries_loaded PRIVATE -fno-sanitize=all)
  target_link_options(uavsec_keep_libraries_loaded PRIVATE -fno-sanitize=all)
endif()

# A full disk, a failing disk or a read-only folder for one folder
# (LD_PRELOAD; tests/tools/fault_test.sh). Without sanitizers: the plotting
# tool (Python) loads it too.
add_library(uavsec_write_faults MODULE tools/write_faults.cpp)
target_compile_options(uavsec_write_faults PRIVATE -fno-sanitize=all)
target_link_options(uavsec_write_faults PRIVATE -fno-sanitize=all)
target_link_libraries(uavsec_write_faults PRIVATE uavsec_warnings ${CMAKE_DL_LIBS})

add_subdirectory(tools)

# libFuzzer targets (preset `fuzz`, clang-16; issue 17): one per input format.
if(UAVSEC_FUZZ)
  add_subdirectory(fuzz)
endif()

# Cross-check against the independent Python implementation of the
# conventions (tests/reference/README.md): rates and energies to 1e-9
# relative, worst case to 1e-4 bit/s/Hz.
add_test(NAME reference.eval_matches_independent_implementation
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reference/check_eval.sh $<TARGET_FILE:uavsec>
                 ${PROJECT_SOURCE_DIR}/scenarios/paper.yaml ${CMAKE_CURRENT_BINARY_DIR}/reference_work)
set_tests_properties(reference.eval_matches_independent_implementation PROPERTIES TIMEOUT 600)

# The layers: the includes point one way (a lint over the sources), and the
# build enforces it: a higher layer's header is not found from a lower
# layer, for every arrow (docs/architecture.md).
add_test(NAME layering.includes_point_down
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/layers_test.sh ${PROJECT_SOURCE_DIR})
foreach(arrow "models;models/scenario.hpp;planners/planner.hpp"
              "planners;planners/ao/ao_planner.hpp;sim/engine.hpp"
              "sim;sim/engine.hpp;sim/io/plan_csv.hpp"
              "io;sim/io/plan_csv.hpp;sim/drivers/compare.hpp"
              "drivers;sim/drivers/compare.hpp;tools/report_table.hpp")
  list(GET arrow 0 layer)
  list(GET arrow 1 allowed)
  list(GET arrow 2 forbidden)
  add_test(NAME layering.${layer}_cannot_include_a_higher_layer
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layering/reversed_include_test.sh ${CMAKE_CXX_COMPILER}
                   ${allowed} ${forbidden} "-I$<JOIN:$<TARGET_PROPERTY:uavsec_${layer},INCLUDE_DIRECTORIES>,;-I>"
           COMMAND_EXPAND_LISTS)
endforeach()

# The Python module (python/, issue 18): each pytest file of tests/python is
# one test, run by the interpreter the module was built for, against this
# build's module and CLI (the tests compare the two).
if(UAVSEC_PYTHON)
  file(GLOB UAVSEC_PYTEST_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py")
  foreach(f IN LISTS UAVSEC_PYTEST_FILES)
    get_filename_component(name "${f}" NAME_WE)
    add_test(NAME python.${name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${f}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python.${name} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;UAVSEC_CLI=$<TARGET_FILE:uavsec>;UAVSEC_SOURCE=${PROJECT_SOURCE_DIR}"
      TIMEOUT 600)
  endforeach()
endif()
