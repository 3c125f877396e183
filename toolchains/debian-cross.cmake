# The part of a Debian cross toolchain file that every target shares; a target's file sets
# CMAKE_SYSTEM_PROCESSOR, TDGR_TARGET_TRIPLE and TDGR_QEMU_NAME, then includes this.
#
# The programs are linked dynamically against the cross toolchain's C and C++ libraries
# (/usr/TRIPLE/lib); qemu finds their loader and libraries with -L (also the multiarch ones,
# /usr/lib/TRIPLE, which qemu falls back to). CTest and doctest's test discovery run every test program
# through CMAKE_CROSSCOMPILING_EMULATOR, so `ctest` runs the cross-built tests as they are.
#
# No CMAKE_FIND_ROOT_PATH: Debian's multiarch layout keeps the target's libraries and CMake configs in
# /usr/lib/TRIPLE (searched through CMAKE_LIBRARY_ARCHITECTURE, which CMake takes from the compiler) and
# header-only libraries in /usr/include, which Debian's cross compilers search after their own include
# directory. So the target's libmujoco-dev (libmujoco-dev:arm64, :armhf), where it is installed, is
# found and linked; without it the build is the runtime core alone (cmake/Dependencies.cmake).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_C_COMPILER ${TDGR_TARGET_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${TDGR_TARGET_TRIPLE}-g++)
find_program(TDGR_QEMU ${TDGR_QEMU_NAME})
if(TDGR_QEMU)
  set(CMAKE_CROSSCOMPILING_EMULATOR "${TDGR_QEMU};-L;/usr/${TDGR_TARGET_TRIPLE}")
else()
  message(WARNING "${TDGR_QEMU_NAME} not found (Debian: qemu-user): the cross build cannot run its tests")
endif()
