# Cross build for 32-bit Arm Linux (ARMv7, hard float) with Debian's cross compiler, tests under qemu:
#   sudo apt-get install g++-arm-linux-gnueabihf qemu-user       (scripts/setup.sh --cross)
#   cmake --preset armhf && cmake --build --preset armhf -j2 && ctest --preset armhf
# The programs are linked dynamically against the cross toolchain's C and C++ libraries
# (/usr/arm-linux-gnueabihf/lib); qemu finds their loader and libraries with -L (also the multiarch ones,
# /usr/lib/arm-linux-gnueabihf, which qemu falls back to). CTest and doctest's test discovery run every
# test program through CMAKE_CROSSCOMPILING_EMULATOR, so `ctest` runs the cross-built tests as they are.
#
# No CMAKE_FIND_ROOT_PATH: Debian's multiarch layout keeps the target's libraries and CMake configs in
# /usr/lib/arm-linux-gnueabihf (searched through CMAKE_LIBRARY_ARCHITECTURE, which CMake takes from the
# compiler) and header-only libraries in /usr/include, which Debian's cross compilers search after their
# own include directory. So libmujoco-dev:armhf, where it is installed, is found and linked; without it
# the build is the runtime core alone (cmake/Dependencies.cmake).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(TDGR_TARGET_TRIPLE arm-linux-gnueabihf)
set(CMAKE_C_COMPILER ${TDGR_TARGET_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${TDGR_TARGET_TRIPLE}-g++)
find_program(TDGR_QEMU qemu-arm)
if(TDGR_QEMU)
  set(CMAKE_CROSSCOMPILING_EMULATOR "${TDGR_QEMU};-L;/usr/${TDGR_TARGET_TRIPLE}")
else()
  message(WARNING "qemu-arm not found (Debian: qemu-user): the cross build cannot run its tests")
endif()
