# End-to-end tests of the command-line program, as a user runs it.
if(TARGET safetwist_cli)
  foreach(case bad_input_exit_2_nothing_written run_writes_outputs failed_run_keeps_partial_output figures check_command
          cli_usage_errors compare_writes_table_and_figures compare_bad_input_exit_2
          sweep_shards_merge_with_gnu_parallel sweep_bad_input_exit_2
          margin_writes_outputs)
    add_test(NAME cli.${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${case}
                     $<TARGET_FILE:safetwist_cli> ${PROJECT_SOURCE_DIR})
    set_tests_properties(cli.${case} PROPERTIES LABELS cli TIMEOUT 300)
  endforeach()
endif()

# The output directory: manifest, what --force may replace, what is never an output, and a
# replacement killed at each of its steps (output_directory_test.cpp); and the same end to
# end, as a user runs the program (output_test.sh).
if(TARGET safetwist_cli_output)
  add_executable(test_cli_output output_directory_test.cpp)
  target_link_libraries(test_cli_output PRIVATE safetwist_cli_output GTest::gtest
                        GTest::gtest_main)
  safetwist_warnings(test_cli_output)
  gtest_discover_tests(test_cli_output DISCOVERY_TIMEOUT 60 PROPERTIES LABELS cli)
endif()
if(TARGET safetwist_cli)
  foreach(case force_refuses_foreign_entries working_directory_is_never_an_output
          scenario_ancestor_is_never_an_output home_is_never_an_output
          users_failed_directory_is_kept empty_directory_replaced_with_force
          failed_write_leaves_earlier_output names_too_long_refused manifest_in_every_output)
    add_test(NAME cli.output.${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/output_test.sh ${case}
                     $<TARGET_FILE:safetwist_cli> ${PROJECT_SOURCE_DIR})
    set_tests_properties(cli.output.${case} PROPERTIES LABELS cli TIMEOUT 300)
  endforeach()
endif()

# `safetwist robot` and the limits a scenario takes from the robot file (robot_test.sh; exit
# 77, skipped, in a build without MuJoCo).
if(TARGET safetwist_cli)
  foreach(case robot_prints_the_file robot_bad_input_exit_2 robot_scenario_checks_and_runs
          from_model_errors_exit_2)
    add_test(NAME cli.${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/robot_test.sh ${case}
                     $<TARGET_FILE:safetwist_cli> ${PROJECT_SOURCE_DIR})
    set_tests_properties(cli.${case} PROPERTIES LABELS cli TIMEOUT 300 SKIP_RETURN_CODE 77)
  endforeach()
endif()
