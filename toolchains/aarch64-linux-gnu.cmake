# Cross build for 64-bit Arm Linux with Debian's cross compiler, tests run under qemu's user mode:
#   sudo apt-get install g++-aarch64-linux-gnu qemu-user       (scripts/setup.sh --cross)
#   cmake --preset aarch64 && cmake --build --preset aarch64 -j2 && ctest --preset aarch64
# The programs are linked dynamically against the cross toolchain's C and C++ libraries
# (/usr/aarch64-linux-gnu/lib); qemu finds their loader and libraries with -L (also the multiarch ones,
# /usr/lib/aarch64-linux-gnu, which qemu falls back to). CTest and doctest's test discovery run every
# test program through CMAKE_CROSSCOMPILING_EMULATOR, so `ctest` runs the cross-built tests as they are.
#
# No CMAKE_FIND_ROOT_PATH: Debian's multiarch layout keeps the target's libraries and CMake configs in
# /usr/lib/aarch64-linux-gnu (searched through CMAKE_LIBRARY_ARCHITECTURE, which CMake takes from the
# compiler) and header-only libraries in /usr/include, which Debian's cross compilers search after their
# own include directory. So libmujoco-dev:arm64, where it is installed, is found and linked; without it
# the build is the runtime core alone (cmake/Dependencies.cmake).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(TDGR_TARGET_TRIPLE aarch64-linux-gnu)
set(CMAKE_C_COMPILER ${TDGR_TARGET_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${TDGR_TARGET_TRIPLE}-g++)
find_program(TDGR_QEMU qemu-aarch64)
if(TDGR_QEMU)
  set(CMAKE_CROSSCOMPILING_EMULATOR "${TDGR_QEMU};-L;/usr/${TDGR_TARGET_TRIPLE}")
else()
  message(WARNING "qemu-aarch64 not found (Debian: qemu-user): the cross build cannot run its tests")
endif()
