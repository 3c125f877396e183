# The runtime core: policy loading from a caller's byte buffer and its verification, generator
# verification, planning, the arena and policy inference. No MuJoCo, no file system, no heap (not one
# reference to malloc, free, operator new or delete: tests/heapfree); builds for any target
# (toolchains/). Eigen and FlatBuffers are used as header-only libraries.
set(TDGR_CORE_SOURCES checksum.cpp mlp.cpp policy_model.cpp policy_inference.cpp generator_file.cpp
    unet_layout.cpp)
list(TRANSFORM TDGR_CORE_SOURCES PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
set(TDGR_CORE_SOURCES "${TDGR_CORE_SOURCES}" PARENT_SCOPE)  # tests/heapfree builds them once more
# The core's settings, for it and for tests/heapfree's copy of it.
function(tdgr_runtime_core_settings target)
  target_include_directories(${target} PUBLIC "${PROJECT_SOURCE_DIR}")
  target_link_libraries(${target} PUBLIC Eigen3::Eigen tdgr_schema PRIVATE tdgr_options)
  if(TDGR_PORTABLE_MLP)
    # One order of operations everywhere: no fused multiply-add where the target has one.
    target_compile_definitions(${target} PUBLIC TDGR_PORTABLE_MLP)
    target_compile_options(${target} PRIVATE -ffp-contract=off)
  endif()
endfunction()
add_library(tdgr_runtime_core STATIC ${TDGR_CORE_SOURCES})
tdgr_runtime_core_settings(tdgr_runtime_core)

# Model files read into caller-owned memory (stdio): for hosts with a file system, not part of the core.
add_library(tdgr_runtime_files STATIC model_file.cpp)
target_include_directories(tdgr_runtime_files PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(tdgr_runtime_files PRIVATE tdgr_options)

# Host-side evaluation of a policy on seeded inputs, for comparing targets (scripts/cross.sh compare).
add_executable(tdgr-policy-eval cli/tdgr_policy_eval.cpp)
target_link_libraries(tdgr-policy-eval PRIVATE tdgr_runtime_core tdgr_runtime_files tdgr_options)

if(TDGR_CORE_ONLY)
  return()
endif()

# The full runtime: tasks and experts, scene loading, the control loop over MuJoCo.
file(GLOB TDGR_TASK_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tasks/*.cpp")
add_library(tdgr_runtime STATIC
  version.cpp
  scene.cpp
  task.cpp
  task_registry.cpp
  policy_loop.cpp
  process_memory.cpp
  ${TDGR_TASK_SOURCES})
target_include_directories(tdgr_runtime PUBLIC "${PROJECT_SOURCE_DIR}")
target_compile_definitions(tdgr_runtime
  PUBLIC TDGR_VERSION="${PROJECT_VERSION}"
  PRIVATE TDGR_MODELS_DIR="${TDGR_MODELS_DIR}")
target_link_libraries(tdgr_runtime PUBLIC tdgr_runtime_core tdgr_runtime_files mujoco::mujoco PRIVATE tdgr_options)

add_executable(tdgr-run cli/tdgr_run.cpp)
target_link_libraries(tdgr-run PRIVATE tdgr_runtime CLI11::CLI11 tdgr_options)
