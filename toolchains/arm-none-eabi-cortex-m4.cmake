# Bare metal: Arm Cortex-M4F (thumb, single-precision FPU, hard-float ABI) with Debian's GNU Arm Embedded
# toolchain and newlib:
#   sudo apt-get install gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
#   cmake --preset cortex-m4 && cmake --build --preset cortex-m4 && cmake --install build/cortex-m4
# Builds the runtime core alone (no MuJoCo, no file system, no tools or tests) with no exceptions, no RTTI
# and no thread-safe statics; examples/embedded links it into firmware for qemu's mps2-an386 board
# (scripts/firmware.sh), where a link map check shows no allocator is linked.
#
# The core's header-only dependencies (Eigen, FlatBuffers) are the build machine's. Eigen has a CMake
# package directory of its own; FlatBuffers' headers are reached through a directory that holds only
# them, because adding /usr/include itself would put glibc's C headers before newlib's.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)  # no startup code to link a test program with
set(TDGR_CORTEX_M_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -ffunction-sections -fdata-sections")
set(CMAKE_C_FLAGS_INIT "${TDGR_CORTEX_M_FLAGS}")
# -Wno-format: newlib's uint32_t is `unsigned long`, which -Wformat refuses for %u although on this
# target both are 32 bits and the core's formatter (tdgr/text_format.hpp) reads it right; the host and
# armhf builds (uint32_t is `unsigned int` there) check every format string.
set(CMAKE_CXX_FLAGS_INIT
    "${TDGR_CORTEX_M_FLAGS} -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -Wno-format")
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=nano.specs -nostartfiles -Wl,--gc-sections")

set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen's CMake package (header-only, the build machine's)")
set(TDGR_HOST_HEADERS "${CMAKE_BINARY_DIR}/host-headers")
if(NOT EXISTS "${TDGR_HOST_HEADERS}/flatbuffers" AND EXISTS /usr/include/flatbuffers)
  file(MAKE_DIRECTORY "${TDGR_HOST_HEADERS}")
  file(CREATE_LINK /usr/include/flatbuffers "${TDGR_HOST_HEADERS}/flatbuffers" SYMBOLIC)
endif()
set(TDGR_FLATBUFFERS_INCLUDE "${TDGR_HOST_HEADERS}" CACHE PATH "FlatBuffers' headers alone")
