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
