# A project of its own that consumes an *installed* tdgr (find_package), as a user's would:
#   host:     cmake -S examples/embedded -B build/example -DCMAKE_PREFIX_PATH=<tdgr's install prefix>
#   firmware: the same with -DCMAKE_TOOLCHAIN_FILE=toolchains/arm-none-eabi-cortex-m4.cmake, the prefix
#             of the core installed for Cortex-M (preset cortex-m4), and -DTDGR_RUN=<the host's tdgr-run>
# (scripts/embedded-example.sh does all of it, and runs both, the firmware under qemu-system-arm).
# The policy becomes flash data at build time: `tdgr-run embed` writes tdgr_policy.h (every size as a
# #define) and tdgr_policy.c (the model's words); the program has no file system and no heap.
cmake_minimum_required(VERSION 3.25)
project(tdgr_embedded_example LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# The stand-in plant's arithmetic in one order on every target (no fused multiply-add where the Cortex-M4F
# has one), like the core's portable kernel, so that host and firmware agree bit for bit.
add_compile_options(-ffp-contract=off)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# Either the installed package, or tdgr's source tree built inside this project (add_subdirectory:
# -DTDGR_SOURCE_DIR=...), where tdgr is a guest: it keeps this project's build type and flags, and
# builds no tests, tools or trainer.
set(TDGR_SOURCE_DIR "" CACHE PATH "tdgr's source tree, to build it as a subproject instead of find_package")
if(TDGR_SOURCE_DIR)
  set(TDGR_CORE_ONLY ON CACHE BOOL "the runtime core alone: this example needs nothing else")
  add_subdirectory("${TDGR_SOURCE_DIR}" tdgr)
else()
  find_package(tdgr 0.1 REQUIRED)
endif()

set(TDGR_EXAMPLE_MODEL "${CMAKE_CURRENT_SOURCE_DIR}/../../tests/core/fixtures/policy.tdgrp"
    CACHE FILEPATH "the exported policy (.tdgrp) to embed")
# The embedding runs on the build machine: the installed package's tdgr-run, or one named for a cross
# build (whose package, built for the target, has no host programs).
if(TARGET tdgr::tdgr-run AND NOT CMAKE_CROSSCOMPILING)
  set(TDGR_RUN "$<TARGET_FILE:tdgr::tdgr-run>")
elseif(NOT TDGR_RUN)
  message(FATAL_ERROR "set TDGR_RUN to the build machine's tdgr-run (it writes the model as C source)")
endif()
set(gen "${CMAKE_CURRENT_BINARY_DIR}/generated")
add_custom_command(
  OUTPUT "${gen}/tdgr_policy.h" "${gen}/tdgr_policy.c"
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${gen}"
  COMMAND "${TDGR_RUN}" embed "${TDGR_EXAMPLE_MODEL}" --name tdgr_policy --out "${gen}"
  DEPENDS "${TDGR_EXAMPLE_MODEL}"
  COMMENT "tdgr-run embed: the policy as flash data"
  VERBATIM)
add_library(embedded_policy STATIC "${gen}/tdgr_policy.c")
target_include_directories(embedded_policy PUBLIC "${gen}")

if(CMAKE_SYSTEM_NAME STREQUAL "Generic")  # bare metal: firmware for qemu's mps2-an386 (Cortex-M4F)
  add_executable(policy_demo.elf policy_demo.cpp firmware/main_firmware.cpp firmware/startup.cpp)
  target_include_directories(policy_demo.elf PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  option(TDGR_EXAMPLE_DELIBERATE_MALLOC "the allocator check's negative control: firmware that calls malloc" OFF)
  if(TDGR_EXAMPLE_DELIBERATE_MALLOC)
    target_sources(policy_demo.elf PRIVATE firmware/deliberate_malloc.cpp)
    target_compile_definitions(policy_demo.elf PRIVATE TDGR_EXAMPLE_DELIBERATE_MALLOC)
  endif()
  target_link_libraries(policy_demo.elf PRIVATE tdgr::runtime_core embedded_policy)
  target_link_options(policy_demo.elf PRIVATE "-T${CMAKE_CURRENT_SOURCE_DIR}/firmware/mps2-an386.ld"
                      "-Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/policy_demo.map")
  # The link map's proof: no allocator (malloc, free, sbrk or their reentrant forms, operator new) in the
  # image, checked after every link; and the image's sizes.
  add_custom_command(TARGET policy_demo.elf POST_BUILD
    COMMAND "${CMAKE_COMMAND}" -DNM=${CMAKE_NM} -DELF=$<TARGET_FILE:policy_demo.elf>
            -DMAP=${CMAKE_CURRENT_BINARY_DIR}/policy_demo.map -P "${CMAKE_CURRENT_SOURCE_DIR}/firmware/check_no_heap.cmake"
    VERBATIM)
else()
  add_executable(policy_demo main_host.cpp policy_demo.cpp)
  target_link_libraries(policy_demo PRIVATE tdgr::runtime_core embedded_policy)
endif()
