# Every dependency comes from a Debian package; a missing one stops configuration with the package name.

macro(tdgr_require found_var what debian_package)
  if(NOT ${found_var})
    message(FATAL_ERROR "tdgr: ${what} not found. Install it with: sudo apt-get install -y ${debian_package}"
                        " (or run scripts/setup.sh)")
  endif()
endmacro()

find_package(Eigen3 3.3 CONFIG QUIET)
tdgr_require(Eigen3_FOUND "Eigen3" "libeigen3-dev")

find_package(FlatBuffers CONFIG QUIET)
tdgr_require(FlatBuffers_FOUND "FlatBuffers" "libflatbuffers-dev flatbuffers-compiler")
if(NOT TARGET flatbuffers::flatc)
  find_program(TDGR_FLATC flatc)
  tdgr_require(TDGR_FLATC "flatc (the FlatBuffers compiler)" "flatbuffers-compiler")
  add_executable(flatbuffers::flatc IMPORTED)
  set_target_properties(flatbuffers::flatc PROPERTIES IMPORTED_LOCATION "${TDGR_FLATC}")
endif()

# MuJoCo's exported target names libqhull_r's headers and needs OpenGL's config.
find_path(TDGR_QHULL_INCLUDE libqhull_r/libqhull_r.h)
tdgr_require(TDGR_QHULL_INCLUDE "qhull headers (needed by MuJoCo's CMake target)" "libqhull-dev")
find_package(OpenGL QUIET)
tdgr_require(OpenGL_FOUND "OpenGL (needed by MuJoCo's CMake config)" "libgl-dev libopengl-dev")
find_package(mujoco CONFIG QUIET)
tdgr_require(mujoco_FOUND "MuJoCo" "libmujoco-dev")

find_package(CLI11 CONFIG QUIET)
tdgr_require(CLI11_FOUND "CLI11" "libcli11-dev")

if(TDGR_BUILD_TESTS)
  find_package(doctest CONFIG QUIET)
  tdgr_require(doctest_FOUND "doctest" "doctest-dev")
endif()
