if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  find_package(CLI11 REQUIRED)
  # The output directory handling (manifest, atomic replacement), a library of its own so that
  # tests/cli/output_directory_test.cpp can drive it step by step.
  add_library(safetwist_cli_output STATIC output_directory.cpp)
  target_include_directories(safetwist_cli_output PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  safetwist_warnings(safetwist_cli_output)

  add_executable(safetwist_cli main.cpp)
  set_target_properties(safetwist_cli PROPERTIES OUTPUT_NAME safetwist
                        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  target_link_libraries(safetwist_cli PRIVATE safetwist_cli_output safetwist::safetwist
                        CLI11::CLI11)
  safetwist_warnings(safetwist_cli)
  target_compile_definitions(safetwist_cli PRIVATE
    SAFETWIST_SCRIPTS_SOURCE="${PROJECT_SOURCE_DIR}/python"
    SAFETWIST_SCRIPTS_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/safetwist")
  install(TARGETS safetwist_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  if(SKBUILD)
    # `pip install .`: the program inside the package, site-packages/safetwist/bin, which the
    # console script `safetwist` (python/safetwist/_cli.py) runs; it finds libmujoco (and
    # Pinocchio's libraries) in the wheels installed beside the package.
    set_target_properties(safetwist_cli PROPERTIES
      INSTALL_RPATH "$ORIGIN/../../mujoco;$ORIGIN/../../cmeel.prefix/lib")
    install(TARGETS safetwist_cli RUNTIME DESTINATION safetwist/bin COMPONENT python)
  endif()
endif()
