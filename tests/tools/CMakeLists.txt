# Command-line tests: each case of cli_test.sh is one CTest test.
foreach(case help direct_then_eval bad_flags bad_scenario bad_plan invalid_plan odd_inputs scenario_show)
  add_test(NAME cli.${case}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:uavsec> ${PROJECT_SOURCE_DIR} ${case})
endforeach()
