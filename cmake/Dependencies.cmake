# Every dependency comes from a Debian package; a missing one stops configuration with the package name.
# The runtime core (TDGR_CORE_ONLY) needs only header-only libraries (Eigen, FlatBuffers) and the host's
# flatc, so a cross build for a target without MuJoCo configures with the cross compiler alone
# (toolchains/, README "Cross builds and the heap-free core").

macro(tdgr_require found_var what debian_package)
  if(NOT ${found_var})
    message(FATAL_ERROR "tdgr: ${what} not found. Install it with: sudo apt-get install -y ${debian_package}"
                        " (or run scripts/setup.sh)")
  endif()
endmacro()

find_package(Eigen3 3.4 CONFIG QUIET)
tdgr_require(Eigen3_FOUND "Eigen3 3.4" "libeigen3-dev")

# On the host, FlatBuffers' CMake config. In a cross build the host's config (under the host's multiarch
# directory) is not searched, and not wanted: its library is the host's. The core uses FlatBuffers as
# header-only (builder code is the trainer's), so the headers and the host's flatc are enough.
find_package(FlatBuffers CONFIG QUIET)
if(NOT FlatBuffers_FOUND)
  find_path(TDGR_FLATBUFFERS_INCLUDE flatbuffers/flatbuffers.h)
  tdgr_require(TDGR_FLATBUFFERS_INCLUDE "FlatBuffers headers" "libflatbuffers-dev")
  add_library(flatbuffers::flatbuffers INTERFACE IMPORTED)
  # /usr/include is searched by Debian's cross compilers already (after their own include directory);
  # naming it again would put the host's C library headers first.
  if(NOT TDGR_FLATBUFFERS_INCLUDE IN_LIST CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES)
    set_target_properties(flatbuffers::flatbuffers PROPERTIES INTERFACE_INCLUDE_DIRECTORIES
                                                              "${TDGR_FLATBUFFERS_INCLUDE}")
  endif()
endif()
if(NOT TARGET flatbuffers::flatc)
  # A program of the build machine, also in a cross build (the generated headers are target-neutral).
  find_program(TDGR_FLATC flatc)
  tdgr_require(TDGR_FLATC "flatc (the FlatBuffers compiler)" "flatbuffers-compiler")
  add_executable(flatbuffers::flatc IMPORTED)
  set_target_properties(flatbuffers::flatc PROPERTIES IMPORTED_LOCATION "${TDGR_FLATC}")
endif()

if(TDGR_BUILD_TESTS)
  find_package(doctest CONFIG QUIET)
  tdgr_require(doctest_FOUND "doctest" "doctest-dev")
endif()

if(TDGR_CORE_ONLY)
  message(STATUS "tdgr: the runtime core only (TDGR_CORE_ONLY): no MuJoCo, tasks, control loop or trainer")
  return()
endif()

# MuJoCo's exported target names libqhull_r's headers and its config asks for OpenGL (which the target
# does not link). In a cross build, a target without OpenGL's development files gets a stand-in for that
# question only (cmake/cross/FindOpenGL.cmake), and a target without MuJoCo gets the runtime core only.
find_path(TDGR_QHULL_INCLUDE libqhull_r/libqhull_r.h)
find_package(OpenGL QUIET)
if(CMAKE_CROSSCOMPILING AND NOT OpenGL_FOUND)
  list(PREPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_LIST_DIR}/cross")
  unset(OpenGL_FOUND)
  unset(OPENGL_FOUND)
  find_package(OpenGL QUIET)
endif()
if(OpenGL_FOUND AND TDGR_QHULL_INCLUDE)
  find_package(mujoco CONFIG QUIET)
endif()
if((CMAKE_CROSSCOMPILING OR NOT PROJECT_IS_TOP_LEVEL) AND NOT mujoco_FOUND)
  message(STATUS "tdgr: no MuJoCo for ${CMAKE_SYSTEM_PROCESSOR} (Debian: libmujoco-dev:<arch>): "
                 "building the runtime core only")
  set(TDGR_CORE_ONLY ON CACHE BOOL "" FORCE)
  return()
endif()
tdgr_require(TDGR_QHULL_INCLUDE "qhull headers (needed by MuJoCo's CMake target)" "libqhull-dev")
tdgr_require(OpenGL_FOUND "OpenGL (needed by MuJoCo's CMake config)" "libgl-dev libopengl-dev")
tdgr_require(mujoco_FOUND "MuJoCo" "libmujoco-dev")

if(TDGR_BUILD_TOOLS)
  find_package(CLI11 CONFIG QUIET)
  tdgr_require(CLI11_FOUND "CLI11" "libcli11-dev")
endif()
