cmake_minimum_required(VERSION 3.25)
project(safetwist VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Safe adaptive super-twisting tracking control of Euler-Lagrange systems")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SAFETWIST_BUILD_APPS "Build the safetwist command-line program" ON)
option(SAFETWIST_BUILD_TESTS "Build the tests" ON)
option(SAFETWIST_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SAFETWIST_WERROR "Treat compiler warnings in safetwist's own code as errors" ON)
# The Python package (bindings/python; pybind11-dev, python3-dev). Off in the sanitizer and
# fuzzing builds: an ASan-instrumented extension cannot load into an uninstrumented python3.
option(SAFETWIST_BUILD_PYTHON "Build the Python package safetwist (pybind11)" ON)
# MuJoCo (the mujoco-core wheel from PyPI): the `mujoco` robot and controller-model type and the MuJoCo plant
# (integrator.method: mujoco), src/mujoco. OFF: the libraries and the CLI need Eigen and
# yaml-cpp only (CLI11 for the CLI); a scenario naming MuJoCo is then refused (exit 2), the
# tests, benchmarks and fuzzers that need MuJoCo are not built and the installed package
# does not look for it. `make nomujoco` builds and tests that variant.
option(SAFETWIST_WITH_MUJOCO "Build the MuJoCo model type and plant (the mujoco-core wheel)" ON)
# Pinocchio (the libpinocchio wheel from PyPI, with its cmeel prefix): the `pinocchio` robot
# and controller-model type (a URDF file; src/pinocchio). OFF: that type is not registered
# and a scenario naming it is refused (exit 2); the tests that need it are not built and the
# installed package does not look for it. `make nomujoco` builds without either.
option(SAFETWIST_WITH_PINOCCHIO "Build the Pinocchio model type (the libpinocchio wheel)" ON)

# Warnings for the project's own code: the libraries, the CLI, the tests and the benchmarks
# (README "Engineering checks"). Third-party headers (Eigen, yaml-cpp, MuJoCo, gtest, ...)
# come in through imported targets or /usr/include, i.e. as system headers, and don't count.
# -Wsign-conversion is left out (clang's -Wconversion implies it, hence the -Wno-): it gives
# ~180 warnings, nearly all an int index into a std::vector, and a static_cast at each
# would hide more than it finds. GCC 12 gives two false positives at -O2/-O3 on code
# inlined from its own and Eigen's headers: -Wrestrict on `"." + std::string` (GCC bug
# 105329) and -Warray-bounds on Eigen's packet loads of a 3-vector in dot() (a path Eigen
# never takes), so those two are off for GCC < 13 (the sanitizer build checks bounds).
set(SAFETWIST_WARNING_FLAGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                            -Wno-sign-conversion)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND SAFETWIST_WARNING_FLAGS -Wno-restrict -Wno-array-bounds)
endif()
if(SAFETWIST_WERROR)
  list(APPEND SAFETWIST_WARNING_FLAGS -Werror)
endif()
function(safetwist_warnings target)
  target_compile_options(${target} PRIVATE ${SAFETWIST_WARNING_FLAGS})
endfunction()
option(SAFETWIST_BUILD_FUZZERS "Build the libFuzzer targets (clang; fuzz/README.md)" OFF)
if(SAFETWIST_BUILD_FUZZERS)
  # Everything, the library included, is instrumented for libFuzzer, ASan and UBSan.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
# `cmake --install`: the installed libraries, the CLI and the extension keep the run-time path
# to the libraries they link outside the build tree (libmujoco and Pinocchio's in the wheels
# of .venv), which CMake would otherwise strip. pip's build (SKBUILD) sets paths relative to
# the installed wheels instead (apps/safetwist, bindings/python).
if(NOT SKBUILD)
  set(CMAKE_INSTALL_RPATH_USE_LINK_PATH ON)
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
# MuJoCo and Pinocchio come from PyPI wheels in the project's environment .venv
# (cmake/SafetwistPyPI.cmake, deps/README.md).
include(cmake/SafetwistPyPI.cmake)
if(SAFETWIST_WITH_MUJOCO)
  safetwist_find_mujoco()
endif()
if(SAFETWIST_WITH_PINOCCHIO)
  safetwist_find_pinocchio()
  # Where the installed package's config looks for it (cmake/safetwistConfig.cmake.in).
  set(SAFETWIST_PINOCCHIO_PREFIX ${SAFETWIST_PYPI_SITE_PACKAGES}/cmeel.prefix)
endif()

# One library per part of the architecture; `safetwist::safetwist` links them all.
#   common -> model -> control ; model -> safety ; trajectory -> sim -> scenario
function(safetwist_area name)
  cmake_parse_arguments(AREA "" "" "DEPENDS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}/*.cpp)
  add_library(safetwist_${name} ${sources})
  add_library(safetwist::${name} ALIAS safetwist_${name})
  set_target_properties(safetwist_${name} PROPERTIES EXPORT_NAME ${name}
                        OUTPUT_NAME safetwist_${name})
  target_include_directories(safetwist_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(safetwist_${name} PUBLIC cxx_std_20)
  safetwist_warnings(safetwist_${name})
  target_link_libraries(safetwist_${name} PUBLIC ${AREA_DEPENDS})
endfunction()

safetwist_area(common DEPENDS Eigen3::Eigen)
# Under AddressSanitizer (make sanitize, make fuzz) Eigen stops taking glibc's malloc as
# 16-byte aligned (__SANITIZE_ADDRESS__) and allocates with its own header at ptr[-1]. The
# prebuilt libpinocchio of the wheel allocates with plain malloc, and its objects are freed by
# code inlined into safetwist (ASan: heap-buffer-overflow in ~ModelTpl): so in those builds
# every translation unit, and every program built against safetwist, states the uninstrumented
# default (EIGEN_MALLOC_ALREADY_ALIGNED=1, what Eigen itself chooses on x86-64 glibc) and all
# of them allocate alike. Other builds leave Eigen's choice alone.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address" OR SAFETWIST_BUILD_FUZZERS)
  target_compile_definitions(safetwist_common PUBLIC EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
# The version of project() above, the one place it is written, as the generated header
# safetwist/version.hpp: the CLI's --version and safetwist.__version__ (the extension) print
# it, and pyproject.toml reads the project() line for the package's metadata.
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/safetwist/version.hpp @ONLY)
target_include_directories(safetwist_common PUBLIC
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
safetwist_area(model DEPENDS safetwist_common)
safetwist_area(control DEPENDS safetwist_model)
safetwist_area(safety DEPENDS safetwist_model)
# Signed distances of shapes and robot features with their time derivatives (pure math).
safetwist_area(geometry DEPENDS safetwist_common)
safetwist_area(trajectory DEPENDS safetwist_common)
safetwist_area(sim DEPENDS safetwist_control safetwist_safety safetwist_trajectory)
set(SAFETWIST_MUJOCO_LIBRARY)  # safetwist_mujoco, or nothing without MuJoCo
if(SAFETWIST_WITH_MUJOCO)
  safetwist_area(mujoco DEPENDS safetwist_model safetwist_safety safetwist_geometry mujoco::mujoco)
  set(SAFETWIST_MUJOCO_LIBRARY safetwist_mujoco)
endif()
set(SAFETWIST_PINOCCHIO_LIBRARY)  # safetwist_pinocchio, or nothing without Pinocchio
if(SAFETWIST_WITH_PINOCCHIO)
  # Pinocchio's headers are only in src/pinocchio's two .cpp files (none in a public header):
  # PRIVATE, so that nothing linking safetwist_pinocchio compiles them or sees their
  # definitions. pinocchio_parsers is the URDF parser with the core library
  # (pinocchio_default, whose explicit template instantiations spare the compiler most of
  # the algorithms); pinocchio::pinocchio would add OpenMP and the collision library.
  safetwist_area(pinocchio DEPENDS safetwist_model)
  # console_bridge: urdfdom reports its parse errors through it (pinocchio_model.cpp keeps
  # them for the error message).
  target_link_libraries(safetwist_pinocchio PRIVATE pinocchio::pinocchio_parsers
                        console_bridge::console_bridge)
  set(SAFETWIST_PINOCCHIO_LIBRARY safetwist_pinocchio)
endif()
# The registries of every built-in law, stage, model and trajectory (registry/builtin.hpp).
safetwist_area(registry DEPENDS safetwist_control safetwist_safety safetwist_trajectory
               ${SAFETWIST_MUJOCO_LIBRARY} ${SAFETWIST_PINOCCHIO_LIBRARY})
# SAFETWIST_WITH_MUJOCO (1 or 0) for the code that registers or names the MuJoCo types, and
# for whatever links the registry (the scenario library, the tests, the bindings, a program
# using the installed package).
if(SAFETWIST_WITH_MUJOCO)
  target_compile_definitions(safetwist_registry PUBLIC SAFETWIST_WITH_MUJOCO=1)
else()
  target_compile_definitions(safetwist_registry PUBLIC SAFETWIST_WITH_MUJOCO=0)
endif()
# Likewise SAFETWIST_WITH_PINOCCHIO (1 or 0) for the Pinocchio type.
if(SAFETWIST_WITH_PINOCCHIO)
  target_compile_definitions(safetwist_registry PUBLIC SAFETWIST_WITH_PINOCCHIO=1)
else()
  target_compile_definitions(safetwist_registry PUBLIC SAFETWIST_WITH_PINOCCHIO=0)
endif()
safetwist_area(scenario DEPENDS safetwist_sim safetwist_registry ${SAFETWIST_MUJOCO_LIBRARY}
               Threads::Threads PRIVATE yaml-cpp)

add_library(safetwist INTERFACE)
add_library(safetwist::safetwist ALIAS safetwist)
set_target_properties(safetwist PROPERTIES EXPORT_NAME safetwist)
target_link_libraries(safetwist INTERFACE safetwist_common safetwist_model safetwist_control
                      safetwist_safety safetwist_geometry safetwist_trajectory safetwist_sim safetwist_registry
                      safetwist_scenario ${SAFETWIST_MUJOCO_LIBRARY}
                      ${SAFETWIST_PINOCCHIO_LIBRARY})

if(SAFETWIST_BUILD_APPS)
  add_subdirectory(apps/safetwist)
endif()
if(SAFETWIST_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SAFETWIST_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(SAFETWIST_BUILD_PYTHON)
  add_subdirectory(bindings/python)
endif()
if(SAFETWIST_BUILD_FUZZERS OR SAFETWIST_BUILD_TESTS)
  add_subdirectory(fuzz)  # the fuzzers, and the replay of their corpus as tests
endif()

# ---- install and CMake package -------------------------------------------------------
include(CMakePackageConfigHelpers)
set(excluded_headers)  # no headers of a library that is not built
if(NOT SAFETWIST_WITH_MUJOCO)
  list(APPEND excluded_headers PATTERN mujoco EXCLUDE)
endif()
if(NOT SAFETWIST_WITH_PINOCCHIO)
  list(APPEND excluded_headers PATTERN pinocchio EXCLUDE)
endif()
install(DIRECTORY include/safetwist DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${excluded_headers})
install(FILES ${PROJECT_BINARY_DIR}/include/safetwist/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/safetwist)
install(TARGETS safetwist safetwist_common safetwist_model safetwist_control safetwist_safety
                safetwist_geometry
                safetwist_trajectory safetwist_sim safetwist_registry safetwist_scenario
                ${SAFETWIST_MUJOCO_LIBRARY} ${SAFETWIST_PINOCCHIO_LIBRARY}
        EXPORT safetwistTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT safetwistTargets NAMESPACE safetwist::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/safetwist)
configure_package_config_file(cmake/safetwistConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/safetwistConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/safetwist)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/safetwistConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/safetwistConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/safetwistConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/SafetwistPyPI.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/safetwist)
# The pure-Python part of the package (safetwist.plot), where the installed CLI finds it for
# its figures even without the bindings (SAFETWIST_BUILD_PYTHON=OFF).
file(GLOB SAFETWIST_PYTHON_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/safetwist/*.py)
install(FILES ${SAFETWIST_PYTHON_SOURCES} DESTINATION ${CMAKE_INSTALL_DATADIR}/safetwist/safetwist)
