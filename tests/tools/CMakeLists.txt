# Command-line tests: each case of cli_test.sh is one CTest test.
foreach(case help straight_then_eval bad_flags bad_scenario bad_plan invalid_plan odd_inputs scenario_show run compare
             compare_bad compare_urban montecarlo montecarlo_paper montecarlo_resume map plugin)
  add_test(NAME cli.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:uavsec> ${PROJECT_SOURCE_DIR} ${case})
endforeach()
if(UAVSEC_WITH_MPI)
  add_test(NAME cli.montecarlo_mpi
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:uavsec> ${PROJECT_SOURCE_DIR} montecarlo_mpi)
  set_tests_properties(cli.montecarlo_mpi PROPERTIES ENVIRONMENT "UAVSEC_MPIEXEC=${MPIEXEC_EXECUTABLE}")
endif()
set_tests_properties(cli.plugin PROPERTIES ENVIRONMENT
  "UAVSEC_EXAMPLE_PLUGIN=$<TARGET_FILE:uavsec_example_plugin>;UAVSEC_NOT_A_PLUGIN=$<TARGET_FILE:uavsec_not_a_plugin>")

# Plotting tool for `uavsec compare` output (needs /usr/bin/python3 with matplotlib).
add_test(NAME plot_compare
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.sh ${PROJECT_SOURCE_DIR}/tools/plot_compare.py)
