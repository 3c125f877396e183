# Cross build for 64-bit Arm Linux with Debian's cross compiler, tests run under qemu's user mode:
#   sudo apt-get install g++-aarch64-linux-gnu qemu-user       (scripts/setup.sh --cross)
#   cmake --preset aarch64 && cmake --build --preset aarch64 -j2 && ctest --preset aarch64
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(TDGR_TARGET_TRIPLE aarch64-linux-gnu)
set(TDGR_QEMU_NAME qemu-aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
