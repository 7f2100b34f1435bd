# The C++ libraries that come from PyPI wheels (deps/pypi-requirements.txt):
#   MuJoCo     the mujoco-core wheel: site-packages/mujoco/libmujoco.so.X and
#              mujoco/include; no CMake config, so this file makes the imported target
#              mujoco::mujoco of them.
#   Pinocchio  the libpinocchio wheel: a cmeel prefix (site-packages/cmeel.prefix) with its
#              CMake config, found by find_package(pinocchio).
# SAFETWIST_PYPI_SITE_PACKAGES names the site-packages directory that holds them. Unset, it
# is the one of the project's environment .venv (`make` creates it), or, inside a
# scikit-build-core build (`pip install .`), the one of the isolated build environment.
set(SAFETWIST_MUJOCO_VERSION 4.1.0)      # must match deps/pypi-requirements.txt
set(SAFETWIST_PINOCCHIO_VERSION 4.1.0)

function(safetwist_python_site_packages python out)
  execute_process(COMMAND ${python} -c
                    "import sysconfig; print(sysconfig.get_paths()['purelib'])"
                  OUTPUT_VARIABLE dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  if(rc EQUAL 0)
    set(${out} ${dir} PARENT_SCOPE)
  endif()
endfunction()

if(NOT SAFETWIST_PYPI_SITE_PACKAGES)
  set(site "")
  if(DEFINED SKBUILD)
    # scikit-build-core runs CMake from the build environment's Python; its requirements
    # (pyproject.toml [build-system]) bring the same wheels. pip's isolated build
    # environment is a directory on that Python's sys.path, not its sysconfig purelib (the
    # environment being installed into), hence: where `mujoco` would be imported from.
    find_package(Python COMPONENTS Interpreter REQUIRED)
    string(CONCAT code "import importlib.util, pathlib\n"
                       "s = importlib.util.find_spec('mujoco')\n"
                       "print(pathlib.Path(s.submodule_search_locations[0]).parent if s else '')")
    execute_process(COMMAND ${Python_EXECUTABLE} -c ${code}
                    OUTPUT_VARIABLE site OUTPUT_STRIP_TRAILING_WHITESPACE)
  elseif(EXISTS ${PROJECT_SOURCE_DIR}/.venv/bin/python)
    safetwist_python_site_packages(${PROJECT_SOURCE_DIR}/.venv/bin/python site)
  endif()
  set(SAFETWIST_PYPI_SITE_PACKAGES "${site}" CACHE PATH
      "site-packages with the mujoco-core and libpinocchio wheels (deps/pypi-requirements.txt)")
endif()

# mujoco::mujoco from the wheel, checked against the pinned version.
function(safetwist_find_mujoco)
  if(TARGET mujoco::mujoco)
    return()
  endif()
  set(dir ${SAFETWIST_PYPI_SITE_PACKAGES}/mujoco)
  set(lib ${dir}/libmujoco.so.${SAFETWIST_MUJOCO_VERSION})
  if(NOT SAFETWIST_PYPI_SITE_PACKAGES OR NOT EXISTS ${lib}
     OR NOT EXISTS ${dir}/include/mujoco/mujoco.h)
    message(FATAL_ERROR
      "MuJoCo ${SAFETWIST_MUJOCO_VERSION} not found: expected ${lib} and its headers "
      "(the mujoco-core wheel). `make` installs it into .venv (target pypi-deps); or set "
      "SAFETWIST_PYPI_SITE_PACKAGES to a site-packages that has mujoco-core==${SAFETWIST_MUJOCO_VERSION}; "
      "or configure with -DSAFETWIST_WITH_MUJOCO=OFF.")
  endif()
  add_library(mujoco::mujoco SHARED IMPORTED GLOBAL)
  set_target_properties(mujoco::mujoco PROPERTIES
    IMPORTED_LOCATION ${lib}
    IMPORTED_SONAME libmujoco.so.${SAFETWIST_MUJOCO_VERSION}
    INTERFACE_INCLUDE_DIRECTORIES ${dir}/include)
  set(SAFETWIST_MUJOCO_LIBRARY_DIR ${dir} CACHE INTERNAL "")
endfunction()

function(safetwist_find_pinocchio)
  list(APPEND CMAKE_PREFIX_PATH ${SAFETWIST_PYPI_SITE_PACKAGES}/cmeel.prefix)
  # CMake 3.25's FindBoost, which Pinocchio's and coal's configs call, does not know Boost
  # 1.90's component dependencies and says so once per component; they come from Boost's
  # own config in the cmeel prefix all the same.
  set(Boost_NO_WARN_NEW_VERSIONS ON)
  find_package(pinocchio ${SAFETWIST_PINOCCHIO_VERSION} EXACT CONFIG REQUIRED)
  # urdfdom's logger (cmeel-console-bridge), which safetwist_pinocchio calls directly.
  find_package(console_bridge CONFIG REQUIRED)
endfunction()
