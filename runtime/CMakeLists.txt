# The runtime core: policy loading from a caller's byte buffer and its verification, generator
# verification, planning, the arena and policy inference. No MuJoCo, no file system, no heap (not one
# reference to malloc, free, operator new or delete: tests/heapfree) and no stdio formatting (its messages
# come from tdgr/text_format.hpp); builds for any target (toolchains/, firmware/ for Cortex-M). Eigen and
# FlatBuffers are used as header-only libraries, privately: the public headers (include/tdgr/) name
# neither, so a consumer needs neither on its include path.
set(TDGR_CORE_SOURCES checksum.cpp mlp.cpp policy_model.cpp policy_inference.cpp generator_file.cpp
    unet_layout.cpp text_format.cpp)
list(TRANSFORM TDGR_CORE_SOURCES PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
set(TDGR_CORE_SOURCES "${TDGR_CORE_SOURCES}" PARENT_SCOPE)  # tests/heapfree builds them once more
set(TDGR_PUBLIC_INCLUDE "${CMAKE_CURRENT_SOURCE_DIR}/include" CACHE INTERNAL "the runtime's public include root")

# A library's settings that every runtime target shares: the public include root, and the project's
# warning and CPU flags for its own sources only (BUILD_INTERFACE: nothing of it reaches an installed
# consumer).
function(tdgr_runtime_library_settings target export_name)
  target_include_directories(${target} PUBLIC "$<BUILD_INTERFACE:${TDGR_PUBLIC_INCLUDE}>"
                                              "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  target_include_directories(${target} PRIVATE "${PROJECT_SOURCE_DIR}")
  target_link_libraries(${target} PRIVATE "$<BUILD_INTERFACE:tdgr_options>")
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${export_name})
  add_library(tdgr::${export_name} ALIAS ${target})
endfunction()

# The core's settings, for it and for tests/heapfree's copy of it.
function(tdgr_runtime_core_settings target)
  target_include_directories(${target} PUBLIC "$<BUILD_INTERFACE:${TDGR_PUBLIC_INCLUDE}>"
                                              "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
  target_link_libraries(${target} PRIVATE "$<BUILD_INTERFACE:Eigen3::Eigen>" "$<BUILD_INTERFACE:tdgr_schema>"
                                          "$<BUILD_INTERFACE:tdgr_options>")
  if(TDGR_PORTABLE_MLP)
    # One order of operations everywhere: no fused multiply-add where the target has one.
    target_compile_definitions(${target} PRIVATE TDGR_PORTABLE_MLP)
    target_compile_options(${target} PRIVATE -ffp-contract=off)
  endif()
endfunction()
add_library(tdgr_runtime_core STATIC ${TDGR_CORE_SOURCES})
tdgr_runtime_core_settings(tdgr_runtime_core)
set_target_properties(tdgr_runtime_core PROPERTIES EXPORT_NAME runtime_core)
add_library(tdgr::runtime_core ALIAS tdgr_runtime_core)

set(TDGR_INSTALL_TARGETS tdgr_runtime_core)
if(CMAKE_SYSTEM_NAME STREQUAL "Generic")  # bare metal (toolchains/arm-none-eabi-*): the core alone
  set(TDGR_INSTALL_TARGETS "${TDGR_INSTALL_TARGETS}" PARENT_SCOPE)
  return()
endif()

# Model files read into caller-owned memory (stdio): for hosts with a file system, not part of the core;
# and the writer of a model as C source (flash data), which the trainer's export shares.
add_library(tdgr_runtime_files STATIC model_file.cpp model_source.cpp)
tdgr_runtime_library_settings(tdgr_runtime_files runtime_files)
target_link_libraries(tdgr_runtime_files PUBLIC tdgr_runtime_core)
list(APPEND TDGR_INSTALL_TARGETS tdgr_runtime_files)
if(TDGR_BUILD_TOOLS)
  # Host-side evaluation of a policy on seeded inputs, for comparing targets (scripts/cross.sh compare).
  add_executable(tdgr-policy-eval cli/tdgr_policy_eval.cpp)
  target_link_libraries(tdgr-policy-eval PRIVATE tdgr_runtime_core tdgr_runtime_files tdgr_schema tdgr_options)
  list(APPEND TDGR_INSTALL_TARGETS tdgr-policy-eval)
endif()

if(NOT TDGR_CORE_ONLY)
  # The full runtime: tasks and experts, scene loading, the control loop over MuJoCo.
  file(GLOB TDGR_TASK_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tasks/*.cpp")
  add_library(tdgr_runtime STATIC
    version.cpp
    scene.cpp
    task.cpp
    hand_tracking.cpp
    task_registry.cpp
    policy_loop.cpp
    process_memory.cpp
    realtime.cpp
    ${TDGR_TASK_SOURCES})
  tdgr_runtime_library_settings(tdgr_runtime runtime)
  target_compile_definitions(tdgr_runtime
    PRIVATE TDGR_VERSION="${PROJECT_VERSION}" TDGR_MODELS_DIR="${TDGR_MODELS_DIR}"
            TDGR_INSTALLED_MODELS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/tdgr/models")
  target_link_libraries(tdgr_runtime PUBLIC tdgr_runtime_core tdgr_runtime_files mujoco::mujoco
                                     PRIVATE "$<BUILD_INTERFACE:Eigen3::Eigen>"
                                             "$<BUILD_INTERFACE:tdgr_schema>")  # version.cpp's report
  list(APPEND TDGR_INSTALL_TARGETS tdgr_runtime)
  if(TDGR_BUILD_TOOLS)
    add_executable(tdgr-run cli/tdgr_run.cpp)
    target_link_libraries(tdgr-run PRIVATE tdgr_runtime CLI11::CLI11 tdgr_schema tdgr_options)
    list(APPEND TDGR_INSTALL_TARGETS tdgr-run)
  endif()
endif()
set(TDGR_INSTALL_TARGETS "${TDGR_INSTALL_TARGETS}" PARENT_SCOPE)
