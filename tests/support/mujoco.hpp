#pragma once
/// \file
/// For the tests that need MuJoCo outside tests/mujoco/: they are skipped (reported as such
/// by ctest) in a build without it (CMake option SAFETWIST_WITH_MUJOCO=OFF, which defines
/// SAFETWIST_WITH_MUJOCO=0 for everything that links the registry).

#include <gtest/gtest.h>

#ifndef SAFETWIST_WITH_MUJOCO
#error "SAFETWIST_WITH_MUJOCO is defined by safetwist_registry (CMakeLists.txt): link it"
#endif

/// Ends the current test as skipped in a build without MuJoCo.
#define SAFETWIST_SKIP_WITHOUT_MUJOCO()                                               \
  do {                                                                                \
    if (!SAFETWIST_WITH_MUJOCO) GTEST_SKIP() << "safetwist was built without MuJoCo"; \
  } while (false)
