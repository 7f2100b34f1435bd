find_package(GTest REQUIRED)
include(GoogleTest)

# Shared by every test program: the allocation counter that enforces the no-allocation
# rule of real-time steps.
add_library(safetwist_test_support STATIC support/allocation_counter.cpp)
target_include_directories(safetwist_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
safetwist_warnings(safetwist_test_support)

# One test program per architecture area: tests/<area>/*_test.cpp -> test_<area>,
# linked against that area's library only.
function(safetwist_area_tests area)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(test_${area} ${sources} ${ARGN})
  target_link_libraries(test_${area} PRIVATE safetwist_test_support)
  target_link_libraries(test_${area} PRIVATE safetwist_${area} GTest::gtest GTest::gtest_main)
  target_include_directories(test_${area} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  safetwist_warnings(test_${area})
  target_compile_definitions(test_${area} PRIVATE
    SAFETWIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${area})
endfunction()

set(areas common model control safety geometry trajectory sim registry scenario)
if(SAFETWIST_WITH_MUJOCO)
  list(APPEND areas mujoco)
endif()
# The Pinocchio tests cross-check it against MuJoCo (and KDL): a build with both.
if(SAFETWIST_WITH_PINOCCHIO AND SAFETWIST_WITH_MUJOCO)
  list(APPEND areas pinocchio)
endif()
foreach(area IN LISTS areas)
  safetwist_area_tests(${area})
endforeach()

# Pinocchio against MuJoCo and KDL on the repository's URDFs (tests/pinocchio). The test
# itself reads the URDFs through urdfdom (for the KDL chain), as kdl_parser would.
if(TARGET test_pinocchio)
  find_package(orocos_kdl REQUIRED)
  target_include_directories(test_pinocchio SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(test_pinocchio PRIVATE safetwist_mujoco ${orocos_kdl_LIBRARIES}
                        urdfdom::urdf_parser)
endif()

# Robot files no one here wrote (tests/robots): arms of example-robot-data, from the pinned
# PyPI package in SAFETWIST_PYPI_SITE_PACKAGES, with both backends. Label `robots`.
if(SAFETWIST_WITH_PINOCCHIO AND SAFETWIST_WITH_MUJOCO)
  set(example_robot_data
      ${SAFETWIST_PYPI_SITE_PACKAGES}/cmeel.prefix/share/example-robot-data/robots)
  if(NOT EXISTS ${example_robot_data}/ur_description/urdf/ur5_robot.urdf)
    message(FATAL_ERROR "example-robot-data not found in ${example_robot_data} "
                        "(deps/pypi-requirements.txt; `make pypi-deps` installs it)")
  endif()
  add_executable(test_robots robots/robot_files_test.cpp)
  target_link_libraries(test_robots PRIVATE safetwist_test_support safetwist_pinocchio
                        safetwist_mujoco safetwist_scenario GTest::gtest GTest::gtest_main)
  target_include_directories(test_robots PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  safetwist_warnings(test_robots)
  target_compile_definitions(test_robots PRIVATE
    SAFETWIST_EXAMPLE_ROBOT_DATA="${example_robot_data}")
  gtest_discover_tests(test_robots DISCOVERY_TIMEOUT 60 PROPERTIES LABELS robots)
endif()

# The tracking-controller contract runs on every registered law (registry/builtin.hpp).
if(TARGET test_control)
  target_link_libraries(test_control PRIVATE safetwist_registry)
endif()

# The MuJoCo tests cross-check the Panda against Orocos KDL (Debian liborocos-kdl-dev).
if(TARGET test_mujoco)
  find_package(orocos_kdl REQUIRED)
  target_include_directories(test_mujoco SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(test_mujoco PRIVATE ${orocos_kdl_LIBRARIES})
  # The task-space barrier tests move obstacles along a sum of sines.
  target_link_libraries(test_mujoco PRIVATE safetwist_trajectory)
endif()

# MuJoCo's errors, warnings, model file limits and the file's actuators through the CLI (exit
# status, DIR.failed, summary.json, the notice, no MUJOCO_LOG.TXT in the working directory).
if(TARGET test_mujoco AND TARGET safetwist_cli)
  foreach(case engine_error_is_a_failed_run warnings_in_summary model_limits_exit_2
          file_actuators_named)
    add_test(NAME mujoco.cli.${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/engine_cli_test.sh ${case}
                     $<TARGET_FILE:safetwist_cli> ${PROJECT_SOURCE_DIR})
    set_tests_properties(mujoco.cli.${case} PROPERTIES LABELS "mujoco;cli" TIMEOUT 300)
  endforeach()
endif()

# The task-space keys through the CLI: a refusal at load is exit status 2 with
# file:line:column and nothing written.
if(TARGET test_mujoco AND TARGET safetwist_cli)
  foreach(case task_space_bad_input_exit_2)
    add_test(NAME cli.${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/task_space_test.sh ${case}
                     $<TARGET_FILE:safetwist_cli> ${PROJECT_SOURCE_DIR})
    set_tests_properties(cli.${case} PROPERTIES LABELS "mujoco;cli" TIMEOUT 300
                         SKIP_RETURN_CODE 77)
  endforeach()
endif()

# The safety tests check the QP solver against NLopt's SLSQP, and run every registered
# stage (registry/builtin.hpp).
if(TARGET test_safety)
  find_package(NLopt CONFIG REQUIRED)
  target_link_libraries(test_safety PRIVATE NLopt::nlopt safetwist_registry)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
# README promises of the CLI that cli_test.sh does not check (cli/promises_test.sh, one case
# each; exit 77: the case cannot be checked in this build, e.g. under AddressSanitizer).
if(TARGET safetwist_cli)
  set(cases unexpected_exception_exits_1)
  if(NOT SAFETWIST_WITH_MUJOCO)
    list(APPEND cases mujoco_scenario_without_mujoco_exits_2)
  endif()
  foreach(case IN LISTS cases)
    add_test(NAME cli.promises.${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/promises_test.sh ${case}
                     $<TARGET_FILE:safetwist_cli> ${PROJECT_SOURCE_DIR})
    set_tests_properties(cli.promises.${case} PROPERTIES LABELS cli TIMEOUT 300
                         SKIP_RETURN_CODE 77)
  endforeach()
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/package/CMakeLists.txt)
  add_subdirectory(package)
endif()
# End-to-end tests of sweep, merge and compare --runs under malformed shards, shards of
# another sweep, limits, runs that stop, and the run seeds.
if(TARGET safetwist_cli)
  foreach(case merge_malformed_shards_exit_2 merge_refuses_shards_of_another_sweep
          sweep_limits_exit_2 sweep_stopped_runs_are_results sweep_seeds_depend_on_seed_and_index)
    add_test(NAME cli.${case}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/merge_test.sh ${case}
                     $<TARGET_FILE:safetwist_cli> ${PROJECT_SOURCE_DIR})
    set_tests_properties(cli.${case} PROPERTIES LABELS cli TIMEOUT 300)
  endforeach()
endif()

# The blocks of docs/scenario.md and of the fuzz dictionaries that the registries generate
# are what `safetwist schema` prints today; on a difference the test prints the diff and the
# command that rewrites them (tools/generated_blocks.py --update). They document the full
# build: a build without MuJoCo registers no mujoco type, so it does not run this test.
if(TARGET safetwist_cli AND SAFETWIST_WITH_MUJOCO)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME docs.generated_blocks
             COMMAND Python3::Interpreter ${PROJECT_SOURCE_DIR}/tools/generated_blocks.py
                     --cli $<TARGET_FILE:safetwist_cli>)
    set_tests_properties(docs.generated_blocks PROPERTIES LABELS docs)
  endif()
endif()
