cmake_minimum_required(VERSION 3.25)
project(tdgr VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)

# Inside another project (add_subdirectory, FetchContent) tdgr is a library and a guest: it leaves the
# host's build type alone, compiles for no particular CPU, and builds no tests, tools or trainer unless
# asked (each option below can still turn them on).
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TDGR_NATIVE "Compile for the host's vector extensions (-march=native; off for a package meant for \
other machines)" ${PROJECT_IS_TOP_LEVEL})
option(TDGR_WERROR "Treat compiler warnings in project code as errors" OFF)
option(TDGR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TDGR_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(TDGR_BUILD_TOOLS "Build the runtime's programs (tdgr-run, tdgr-policy-eval)" ${PROJECT_IS_TOP_LEVEL})
option(TDGR_INSTALL "Generate install rules (the libraries, headers, CMake package, pkg-config files, \
scenes and programs)" ${PROJECT_IS_TOP_LEVEL})
option(TDGR_CORE_ONLY "Build only the runtime core (policy loading, verification, planning, arena, inference): \
no MuJoCo, tasks, control loop or trainer. Cross builds, and a host project without MuJoCo, fall back to it" OFF)
# On by default: a policy validated by the trainer on the host must act with the same bits on the robot
# (issue 8: within 1e-6; Eigen's kernel differs by up to 5.7e-6 on aarch64), for about 1.1 times the time
# per action. OFF trades that for Eigen's kernel, whose last bits follow the target's vector width.
option(TDGR_PORTABLE_MLP "Policy inference in one fixed order of float operations, bit-identical on every \
target (runtime/mlp.cpp); off: Eigen's kernel, whose last bits follow the target's vector width" ON)
option(TDGR_BUILD_TRAINER "Build the trainer, its tests and the benchmarks (off: the runtime alone)"
       ${PROJECT_IS_TOP_LEVEL})
option(TDGR_BUILD_BENCH "Build the benchmarks (with the trainer)" ON)
if((TDGR_BUILD_TESTS OR TDGR_BUILD_TRAINER) AND NOT TDGR_BUILD_TOOLS)
  message(FATAL_ERROR "tdgr: TDGR_BUILD_TESTS and TDGR_BUILD_TRAINER need TDGR_BUILD_TOOLS=ON (the tests run "
                      "tdgr-run)")
endif()

include(cmake/Dependencies.cmake)
include(cmake/CompilerOptions.cmake)

# Where the MJCF scenes live. Executables look here unless TDGR_MODELS_DIR is set in the environment.
set(TDGR_MODELS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/models" CACHE PATH "Directory of the MJCF scene files")

add_subdirectory(schema)
add_subdirectory(runtime)
if(NOT TDGR_CORE_ONLY AND TDGR_BUILD_TRAINER)
  add_subdirectory(trainer)
  if(TDGR_BUILD_BENCH)
    add_subdirectory(bench)
  endif()
endif()
if(TDGR_INSTALL)
  include(cmake/Install.cmake)
endif()

if(TDGR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
