find_package(benchmark REQUIRED)
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cpp)
if(NOT SAFETWIST_WITH_MUJOCO)  # these time MuJoCo's own calls and the MuJoCo barriers (below)
  list(FILTER sources EXCLUDE REGEX "/(performance|task_space)_benchmark[.]cpp$")
endif()
foreach(src ${sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE safetwist::safetwist benchmark::benchmark)
  safetwist_warnings(${name})
  target_compile_definitions(${name} PRIVATE SAFETWIST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# safety_benchmark times the projector against NLopt's SLSQP on the same QPs.
if(TARGET safety_benchmark)
  find_package(NLopt CONFIG REQUIRED)
  target_link_libraries(safety_benchmark PRIVATE NLopt::nlopt)
  target_include_directories(safety_benchmark PRIVATE ${PROJECT_SOURCE_DIR}/tests)
endif()

# performance_benchmark calls MuJoCo directly for its anchors (mj_loadXML, mj_step,
# mj_forward on its own mjModel / mjData), not only through safetwist::mujoco.
if(TARGET performance_benchmark)
  target_link_libraries(performance_benchmark PRIVATE mujoco::mujoco)
endif()
# task_space_benchmark likewise (its mj_step anchors and the closed-loop plant).
if(TARGET task_space_benchmark)
  target_link_libraries(task_space_benchmark PRIVATE mujoco::mujoco)
endif()
