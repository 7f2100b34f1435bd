# The library as another project uses it: install it into a scratch prefix, then configure,
# build and run a small consumer with find_package(safetwist) and the namespaced target.
set(prefix ${CMAKE_CURRENT_BINARY_DIR}/install)
set(consumer_build ${CMAKE_CURRENT_BINARY_DIR}/consumer-build)
add_test(NAME package.install
         COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${prefix})
# The consumer gets this build's CMAKE_CXX_FLAGS: under `make sanitize` the installed
# libraries are instrumented, and a program linking them must be too.
# Without MuJoCo (SAFETWIST_WITH_MUJOCO=OFF) the consumer is configured with MuJoCo's
# package made unfindable: the installed package must not look for it.
if(SAFETWIST_WITH_MUJOCO)
  set(without_mujoco OFF)
else()
  set(without_mujoco ON)
endif()
add_test(NAME package.find_package_consumer
         COMMAND ${CMAKE_COMMAND} -D PREFIX=${prefix} -D BUILD=${consumer_build}
                 -D SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
                 -D WITHOUT_MUJOCO=${without_mujoco}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/build_consumer.cmake)
set_tests_properties(package.install PROPERTIES FIXTURES_SETUP safetwist_installed LABELS package)
set_tests_properties(package.find_package_consumer PROPERTIES
                     FIXTURES_REQUIRED safetwist_installed LABELS package TIMEOUT 600)
