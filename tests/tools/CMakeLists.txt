# Command-line tests: each case of cli_test.sh is one CTest test.
foreach(case numbers_close help straight_then_eval certify bad_flags bad_scenario bad_plan invalid_plan odd_inputs scenario_show run
             montecarlo_resume map plugin)
  add_test(NAME cli.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:uavsec> ${PROJECT_SOURCE_DIR} ${case})
endforeach()

# A researcher's first hour (issue 14): one case per complaint.
foreach(case plan_knows_its_scenario worst_case_words out_folder_holds_one_run narrow_tables helpful_messages
             scenario_show_reads_well)
  add_test(NAME first_hour.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/first_hour_test.sh $<TARGET_FILE:uavsec> ${PROJECT_SOURCE_DIR} ${case})
endforeach()

# uavsec sweep and --set (issue 16). The cases that plan run once under
# each BLAS, as the solver cases of cli_test.sh below.
foreach(case set_everywhere bad_vary)
  add_test(NAME sweep.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:uavsec> ${PROJECT_SOURCE_DIR} ${case})
endforeach()

# Outputs that survive SIGKILL at 50 moments of each command (issue 17).
foreach(case compare montecarlo sweep)
  add_test(NAME kill.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/kill_test.sh $<TARGET_FILE:uavsec> ${PROJECT_SOURCE_DIR} ${case})
endforeach()

# A full disk, a failing disk, a read-only folder (issue 17).
foreach(case full_disk disk_fills io_error read_only)
  add_test(NAME fault.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_test.sh $<TARGET_FILE:uavsec> ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE:uavsec_write_faults> ${case})
endforeach()

# Resource limits (issue 17): refused up front; the estimate against the
# peak RSS, which only the plain builds measure (a sanitizer's shadow
# memory and quarantine are not uavsec's).
add_test(NAME memory.refused COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/memory_test.sh $<TARGET_FILE:uavsec> ${PROJECT_SOURCE_DIR} refused)
if(NOT UAVSEC_ADDRESS_SANITIZER AND NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME memory.bounds_peak_rss
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/memory_test.sh $<TARGET_FILE:uavsec> ${PROJECT_SOURCE_DIR} bounds_peak_rss)
endif()

# cmake --install, then the out-of-tree plugin of docs/examples/plugin
# built against the installed package (issue 14).
add_test(NAME install.out_of_tree_plugin
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})

# The cases that plan with IPOPT and CSDP run once under each BLAS
# (tests/CMakeLists.txt): <variant>.cli.<case>, e.g. openblas.cli.compare.
set(solver_cases compare compare_bad compare_urban montecarlo montecarlo_paper robust)
set(sweep_cases sweep_matches_compare sweep_threads sweep_resume)
if(UAVSEC_WITH_MPI)
  list(APPEND solver_cases montecarlo_mpi)
  list(APPEND sweep_cases sweep_mpi)
endif()
list(APPEND solver_cases ${sweep_cases})
set(variants ${UAVSEC_BLAS_VARIANTS})
if(NOT variants)
  set(variants none)  # no known BLAS folder: once, under the system's libblas.so.3
endif()
foreach(v IN LISTS variants)
  foreach(case IN LISTS solver_cases)
    if(v STREQUAL "none")
      set(name cli.${case})
    else()
      set(name ${v}.cli.${case})
    endif()
    if(case MATCHES "^sweep_(.*)$")
      add_test(NAME ${name}
               COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_test.sh $<TARGET_FILE:uavsec> ${PROJECT_SOURCE_DIR}
                       ${CMAKE_MATCH_1})
    else()
      add_test(NAME ${name}
               COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:uavsec> ${PROJECT_SOURCE_DIR} ${case})
    endif()
    set(env "")
    if(case STREQUAL "montecarlo_mpi" OR case STREQUAL "sweep_mpi")
      list(APPEND env "UAVSEC_MPIEXEC=${MPIEXEC_EXECUTABLE}")
      if(UAVSEC_ADDRESS_SANITIZER)
        # Open MPI's components stay loaded, so LeakSanitizer names them
        # (tests/sanitizers/keep_libraries_loaded.cpp, lsan.supp).
        list(APPEND env "LD_PRELOAD=$<TARGET_FILE:uavsec_keep_libraries_loaded>")
        if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
          # GCC's shared ASan runtime would insist on coming first.
          list(APPEND env "ASAN_OPTIONS=verify_asan_link_order=0")
        endif()
      endif()
    endif()
    if(NOT v STREQUAL "none")
      # cli_test.sh checks that the run's output files name this BLAS.
      list(APPEND env "UAVSEC_EXPECT_BLAS_DIR=${UAVSEC_BLAS_${v}_BLAS_DIR}")
      set_tests_properties(${name} PROPERTIES
        ENVIRONMENT_MODIFICATION "LD_LIBRARY_PATH=path_list_prepend:${UAVSEC_BLAS_${v}_DIRS}"
        FIXTURES_REQUIRED ${v} LABELS ${UAVSEC_BLAS_${v}_LABEL})
    endif()
    if(env)
      set_tests_properties(${name} PROPERTIES ENVIRONMENT "${env}")
    endif()
  endforeach()
endforeach()
# The longest tests first under ctest -j, so that a stage does not end on
# one long test running alone (ctest starts tests in decreasing COST until
# it has measured them; a fresh build has not). Seconds in the asan stage
# (session 15; about 4.6 x the ci stage's).
set(solver_costs compare_urban 950 compare 730 sweep_mpi 175 sweep_resume 150 robust 70 sweep_threads 70
                 sweep_matches_compare 40 montecarlo_mpi 25)
foreach(v IN LISTS variants)
  set(prefix "${v}.")
  if(v STREQUAL "none")
    set(prefix "")
  endif()
  set(pairs ${solver_costs})
  while(pairs)
    list(POP_FRONT pairs case cost)
    if(TEST ${prefix}cli.${case})
      set_tests_properties(${prefix}cli.${case} PROPERTIES COST ${cost})
    endif()
  endwhile()
endforeach()
set_tests_properties(kill.sweep PROPERTIES COST 175)
set_tests_properties(kill.compare PROPERTIES COST 90)
set_tests_properties(kill.montecarlo PROPERTIES COST 31)
set_tests_properties(fault.disk_fills PROPERTIES COST 230)
set_tests_properties(cli.montecarlo_resume PROPERTIES COST 110)
set_tests_properties(cli.plugin PROPERTIES ENVIRONMENT
  "UAVSEC_EXAMPLE_PLUGIN=$<TARGET_FILE:uavsec_example_plugin>;UAVSEC_NOT_A_PLUGIN=$<TARGET_FILE:uavsec_not_a_plugin>")

# Plotting tool for `uavsec compare` output (needs /usr/bin/python3 with matplotlib).
add_test(NAME plot_compare
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.sh ${PROJECT_SOURCE_DIR}/tools/plot_compare.py)

# The growth study's table (tools/growth_study.sh) on two small cases.
add_test(NAME tools.growth_study
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/growth_study_test.sh $<TARGET_FILE_DIR:uavsec> ${PROJECT_SOURCE_DIR})

# The relaxation's upper bound of the worst-case SEE (bench/robust_relaxation.cpp).
if(UAVSEC_BUILD_BENCHMARKS)
  add_test(NAME tools.robust_relaxation
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robust_relaxation_test.sh
                   $<TARGET_FILE:uavsec_robust_relaxation> $<TARGET_FILE:uavsec> ${PROJECT_SOURCE_DIR})
endif()

# Under AddressSanitizer the command-line tests run uavsec without looking
# for stack use after return (on by default since LLVM 15): its fake stack
# frames made their end-to-end runs 1.5 - 2.5x slower, and the asan stage
# did not fit CI's time (docs/reliability.md). The unit tests keep it.
if(UAVSEC_ADDRESS_SANITIZER)
  get_property(command_line_tests DIRECTORY PROPERTY TESTS)
  set_property(TEST ${command_line_tests} APPEND PROPERTY ENVIRONMENT_MODIFICATION
               "ASAN_OPTIONS=string_append::detect_stack_use_after_return=0")
endif()
