# The Python package `safetwist` (issue 9): the pybind11 extension `safetwist._safetwist`
# and the pure-Python modules of python/safetwist/, assembled in <build>/python/safetwist so
# that `PYTHONPATH=<build>/python python3 -c 'import safetwist'` works without installing.
# Debian's /usr/bin/python3 is the interpreter (it has numpy and matplotlib; a python3
# earlier on PATH may be another one without them).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the bindings are built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

set(SAFETWIST_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
# NO_EXTRAS: no LTO (its -fno-fat-lto-objects stops clang-tidy, and the libraries are not
# LTO objects anyway) and no stripping.
pybind11_add_module(_safetwist NO_EXTRAS safetwist_module.cpp registry_bindings.cpp)
target_link_libraries(_safetwist PRIVATE safetwist::safetwist)
safetwist_warnings(_safetwist)
set_target_properties(_safetwist PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SAFETWIST_PYTHON_DIR}/safetwist)

file(GLOB package_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/safetwist/*.py)
set(package_outputs)
foreach(src ${package_sources})
  get_filename_component(name ${src} NAME)
  set(out ${SAFETWIST_PYTHON_DIR}/safetwist/${name})
  add_custom_command(OUTPUT ${out} COMMAND ${CMAKE_COMMAND} -E copy ${src} ${out} DEPENDS ${src})
  list(APPEND package_outputs ${out})
endforeach()
add_custom_target(safetwist_python_package ALL DEPENDS ${package_outputs})
add_dependencies(_safetwist safetwist_python_package)

if(SKBUILD)
  # `pip install .` (scikit-build-core, pyproject.toml): the wheel is the component `python`
  # only (install.components), i.e. site-packages/safetwist/ with the extension, the Python
  # modules and the CLI in safetwist/bin (apps/safetwist). The extension finds libmujoco (and
  # Pinocchio's libraries) in the mujoco-core (and libpinocchio) wheels that the package
  # depends on, installed beside it in the same site-packages.
  set_target_properties(_safetwist PROPERTIES
    INSTALL_RPATH "$ORIGIN/../mujoco;$ORIGIN/../cmeel.prefix/lib")
  install(TARGETS _safetwist LIBRARY DESTINATION safetwist COMPONENT python)
  install(FILES ${package_sources} DESTINATION safetwist COMPONENT python)
else()
  # Installed into <prefix>/lib/python3/dist-packages: with the default prefix /usr/local that
  # is on the sys.path of Debian's python3.
  set(SAFETWIST_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE PATH
      "Where the install puts the package (relative: to CMAKE_INSTALL_PREFIX)")
  install(TARGETS _safetwist LIBRARY DESTINATION ${SAFETWIST_PYTHON_INSTALL_DIR}/safetwist)
  install(FILES ${package_sources} DESTINATION ${SAFETWIST_PYTHON_INSTALL_DIR}/safetwist)
endif()

if(SAFETWIST_BUILD_TESTS AND TARGET safetwist_cli)
  add_test(NAME python.pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --ignore=${PROJECT_SOURCE_DIR}/tests/python/test_threads.py
                   ${PROJECT_SOURCE_DIR}/tests/python
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${SAFETWIST_PYTHON_DIR};SAFETWIST_CLI=$<TARGET_FILE:safetwist_cli>;PYTHONDONTWRITEBYTECODE=1")
  # The threads and GIL test on its own: `make tsan` runs it (and only it) under
  # ThreadSanitizer; it measures wall time, so ctest gives it the machine (RUN_SERIAL).
  add_test(NAME python.threads
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/python/test_threads.py
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.threads PROPERTIES RUN_SERIAL ON LABELS "python;threads"
    ENVIRONMENT "PYTHONPATH=${SAFETWIST_PYTHON_DIR};SAFETWIST_CLI=$<TARGET_FILE:safetwist_cli>;PYTHONDONTWRITEBYTECODE=1")
endif()

if(SAFETWIST_BUILD_TESTS)
  # The example keeps working: a short run of it, figures into the build tree.
  add_test(NAME python.example_safety_layer_on_off
           COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/safety_layer_on_off.py
                   --duration 8 --out ${PROJECT_BINARY_DIR}/example-out
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.example_safety_layer_on_off PROPERTIES
    ENVIRONMENT "PYTHONPATH=${SAFETWIST_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1"
    PASS_REGULAR_EXPRESSION "reference_shaping +max phi\\(q\\) = -")
endif()
