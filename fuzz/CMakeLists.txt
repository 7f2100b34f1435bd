# Fuzz targets (fuzz/README.md). Each target is one file defining LLVMFuzzerTestOneInput:
#   scenario_loader_fuzzer.cpp  bytes -> YAML text -> loadScenarioFromString (+ makeSimulator)
#   projection_fuzzer.cpp       bytes -> constraints and q_d -> PolyhedralProjector & co.
#   csv_trajectory_fuzzer.cpp   bytes -> CSV text -> trajectory::parseCsvTrajectory
#   set_override_fuzzer.cpp     bytes -> --set lines on a fixed valid scenario
#   merge_readers_fuzzer.cpp    bytes -> sweep.txt and runs.csv of up to 3 shards -> merge
#   model_loader_fuzzer.cpp     bytes -> an MJCF / URDF file -> mujoco::MujocoModel
#
# SAFETWIST_BUILD_FUZZERS=ON (clang only): <target>_fuzzer, linked with libFuzzer; the
# top-level CMakeLists.txt then instruments the whole library (fuzzer-no-link, ASan, UBSan).
# SAFETWIST_BUILD_TESTS=ON (any compiler): <target>_replay, the same file with
# replay_main.cpp instead of libFuzzer, run by ctest on the committed corpus
# fuzz/corpus/<target>/, so that every corpus entry is a regression test.
set(SAFETWIST_FUZZ_TARGETS scenario_loader projection csv_trajectory set_override merge_readers)
if(SAFETWIST_WITH_MUJOCO)
  list(APPEND SAFETWIST_FUZZ_TARGETS model_loader)  # MuJoCo's model parser
endif()
set(scenario_loader_libraries safetwist_scenario)
set(projection_libraries safetwist_safety)
set(csv_trajectory_libraries safetwist_trajectory)
set(set_override_libraries safetwist_scenario)
set(merge_readers_libraries safetwist_scenario)
set(model_loader_libraries safetwist_mujoco)

function(safetwist_fuzz_common target)
  target_compile_definitions(${target} PRIVATE SAFETWIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(COMMAND safetwist_warnings)
    safetwist_warnings(${target})  # the project's warning flags (top-level CMakeLists.txt)
  else()
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  endif()
endfunction()

if(SAFETWIST_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SAFETWIST_BUILD_FUZZERS needs clang++ (libFuzzer): "
                        "cmake -DCMAKE_CXX_COMPILER=clang++ ... (or `make fuzz`)")
  endif()
  foreach(target IN LISTS SAFETWIST_FUZZ_TARGETS)
    add_executable(${target}_fuzzer ${target}_fuzzer.cpp)
    target_link_libraries(${target}_fuzzer PRIVATE ${${target}_libraries})
    target_link_options(${target}_fuzzer PRIVATE -fsanitize=fuzzer)
    safetwist_fuzz_common(${target}_fuzzer)
  endforeach()
endif()

if(SAFETWIST_BUILD_TESTS)
  foreach(target IN LISTS SAFETWIST_FUZZ_TARGETS)
    add_executable(${target}_replay replay_main.cpp ${target}_fuzzer.cpp)
    target_link_libraries(${target}_replay PRIVATE ${${target}_libraries})
    safetwist_fuzz_common(${target}_replay)
    add_test(NAME fuzz.replay_${target}
             COMMAND ${target}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    set_tests_properties(fuzz.replay_${target} PROPERTIES LABELS fuzz TIMEOUT 600)
  endforeach()
endif()
