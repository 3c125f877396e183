# The deployable runtime: tasks and experts, scene loading, (later) model loading, arena and control loop.
file(GLOB TDGR_TASK_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tasks/*.cpp")
add_library(tdgr_runtime STATIC
  version.cpp
  scene.cpp
  task.cpp
  task_registry.cpp
  mlp.cpp
  policy_model.cpp
  policy_loop.cpp
  generator_file.cpp
  ${TDGR_TASK_SOURCES})
target_include_directories(tdgr_runtime PUBLIC "${PROJECT_SOURCE_DIR}")
target_compile_definitions(tdgr_runtime
  PUBLIC TDGR_VERSION="${PROJECT_VERSION}"
  PRIVATE TDGR_MODELS_DIR="${TDGR_MODELS_DIR}")
target_link_libraries(tdgr_runtime PUBLIC mujoco::mujoco Eigen3::Eigen tdgr_schema PRIVATE tdgr_options)

add_executable(tdgr-run cli/tdgr_run.cpp)
target_link_libraries(tdgr-run PRIVATE tdgr_runtime CLI11::CLI11 tdgr_options)
