# Cross build for 32-bit Arm Linux (ARMv7, hard float) with Debian's cross compiler, tests under qemu:
#   sudo apt-get install g++-arm-linux-gnueabihf qemu-user       (scripts/setup.sh --cross)
#   cmake --preset armhf && cmake --build --preset armhf -j2 && ctest --preset armhf
set(CMAKE_SYSTEM_PROCESSOR arm)
set(TDGR_TARGET_TRIPLE arm-linux-gnueabihf)
set(TDGR_QEMU_NAME qemu-arm)
include(${CMAKE_CURRENT_LIST_DIR}/debian-cross.cmake)
