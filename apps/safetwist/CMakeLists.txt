if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  find_package(CLI11 REQUIRED)
  add_executable(safetwist_cli main.cpp output_directory.cpp)
  set_target_properties(safetwist_cli PROPERTIES OUTPUT_NAME safetwist
                        RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  target_link_libraries(safetwist_cli PRIVATE safetwist::safetwist CLI11::CLI11)
  safetwist_warnings(safetwist_cli)
  target_compile_definitions(safetwist_cli PRIVATE
    SAFETWIST_SCRIPTS_SOURCE="${PROJECT_SOURCE_DIR}/python"
    SAFETWIST_SCRIPTS_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/safetwist")
  install(TARGETS safetwist_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
