# cmake -D PREFIX=... -D BUILD=... -D SOURCE=... [-D CXX_FLAGS=...] [-D WITHOUT_MUJOCO=ON]
#       -P build_consumer.cmake
# WITHOUT_MUJOCO: MuJoCo's package cannot be found (CMAKE_DISABLE_FIND_PACKAGE_mujoco), so
# that a find_dependency(mujoco) in the installed config fails the configure.
file(REMOVE_RECURSE ${BUILD})
set(extra)
if(WITHOUT_MUJOCO)
  set(extra -DCMAKE_DISABLE_FIND_PACKAGE_mujoco=ON)
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE} -B ${BUILD} -DCMAKE_PREFIX_PATH=${PREFIX}
                        -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" ${extra}
                RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "configuring the consumer failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "building the consumer failed")
endif()
execute_process(COMMAND ${BUILD}/consumer RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message("${out}")
if(rc OR NOT out MATCHES "tau finite")
  message(FATAL_ERROR "the consumer failed: ${rc}")
endif()
