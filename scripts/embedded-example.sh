#!/usr/bin/env bash
# The embedded user's path end to end (issue 18), as CI runs it:
#  1. tdgr installed from a host build into a prefix (cmake --install), and examples/embedded configured
#     against it with find_package(tdgr) as another project would, built and run;
#  2. the same example through pkg-config alone (no CMake);
#  3. the runtime core built for Cortex-M4F (preset cortex-m4, arm-none-eabi + newlib) and installed,
#     the example linked as firmware against that package, its link map checked for any allocator, its
#     sizes printed, and (with qemu-system-arm) run on the mps2-an386 board: its actions must equal the
#     host's bit for bit.
#   scripts/embedded-example.sh [HOST_BUILD_DIR]   (default build/ci, configured and built)
# Needs gcc-arm-none-eabi, libnewlib-arm-none-eabi, libstdc++-arm-none-eabi-newlib and qemu-system-arm
# (scripts/setup.sh --embedded).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
host_build="${1:-build/ci}"
jobs="${JOBS:-$(nproc)}"
out=build/embedded-example
rm -rf "$out"
mkdir -p "$out"
prefix="$root/$out/prefix-host"

echo "== install (host): $host_build -> $prefix"
cmake --install "$host_build" --prefix "$prefix" >"$out/install-host.log"
echo "== example (host, find_package)"
cmake -S examples/embedded -B "$out/host" -DCMAKE_PREFIX_PATH="$prefix" >"$out/host-configure.log"
cmake --build "$out/host" -j "$jobs" >"$out/host-build.log"
"$out/host/policy_demo" >"$out/host.txt"
head -n 1 "$out/host.txt"
tail -n 1 "$out/host.txt"

echo "== example (host, pkg-config)"
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
gcc -std=c11 -O2 -c "$out/host/generated/tdgr_policy.c" -I"$out/host/generated" -o "$out/pc_policy.o"
# shellcheck disable=SC2046
g++ -std=c++17 -O2 examples/embedded/main_host.cpp examples/embedded/policy_demo.cpp "$out/pc_policy.o" \
  -I"$out/host/generated" $(pkg-config --cflags tdgr-runtime-core) $(pkg-config --libs tdgr-runtime-core) \
  -o "$out/policy_demo_pc"
"$out/policy_demo_pc" | cmp - "$out/host.txt"
echo "pkg-config build: the same output"

echo "== example (host, tdgr as a subproject: add_subdirectory, Debug)"
cmake -S examples/embedded -B "$out/vendored" -DTDGR_SOURCE_DIR="$root" -DCMAKE_BUILD_TYPE=Debug \
  -DTDGR_RUN="$prefix/bin/tdgr-run" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >"$out/vendored-configure.log"
cmake --build "$out/vendored" -j "$jobs" >"$out/vendored-build.log"
"$out/vendored/policy_demo" | cmp - "$out/host.txt"
grep -q "^CMAKE_BUILD_TYPE:STRING=Debug$" "$out/vendored/CMakeCache.txt" ||
  { echo "embedded-example: error: tdgr as a subproject changed the host's build type" >&2; exit 1; }
if grep -q -- "-march=native" "$out/vendored/compile_commands.json"; then
  echo "embedded-example: error: tdgr as a subproject compiled with -march=native" >&2; exit 1
fi
if [ -e "$out/vendored/tdgr/tests" ] || [ -e "$out/vendored/tdgr/runtime/tdgr-run" ]; then
  echo "embedded-example: error: tdgr as a subproject built its tests or tools" >&2; exit 1
fi
echo "subproject build: the same output; the host's build type kept, no -march=native, no tests or tools"

echo "== runtime core for Cortex-M4F (preset cortex-m4), installed"
cmake --preset cortex-m4 >"$out/cortex-m4-configure.log"
cmake --build --preset cortex-m4 -j "$jobs" >"$out/cortex-m4-build.log"
cmake --install build/cortex-m4 >"$out/cortex-m4-install.log"
echo "== firmware (find_package from the Cortex-M prefix; the link map checked for allocators)"
cmake -S examples/embedded -B "$out/firmware" --toolchain "$root/toolchains/arm-none-eabi-cortex-m4.cmake" \
  -DCMAKE_PREFIX_PATH="$root/build/cortex-m4/prefix" -DTDGR_RUN="$prefix/bin/tdgr-run" >"$out/firmware-configure.log"
cmake --build "$out/firmware" -j "$jobs" | grep -E "no allocator|allocator" || true
elf="$out/firmware/policy_demo.elf"
test -f "$elf"
# The check's negative control: the same firmware with one malloc must be refused.
cmake -S examples/embedded -B "$out/firmware-malloc" --toolchain "$root/toolchains/arm-none-eabi-cortex-m4.cmake" \
  -DCMAKE_PREFIX_PATH="$root/build/cortex-m4/prefix" -DTDGR_RUN="$prefix/bin/tdgr-run" \
  -DTDGR_EXAMPLE_DELIBERATE_MALLOC=ON >"$out/firmware-malloc-configure.log"
if cmake --build "$out/firmware-malloc" -j "$jobs" >"$out/firmware-malloc-build.log" 2>&1; then
  echo "embedded-example: error: firmware with a malloc passed the allocator check" >&2
  exit 1
fi
grep -q "firmware links an allocator" "$out/firmware-malloc-build.log"
grep -o "allocator linked: .*" "$out/firmware-malloc-build.log" | head -n 1 |
  sed 's/^/  negative control (one malloc) refused, /'
grep -q "allocator linked: .*malloc" "$out/firmware-malloc-build.log"
arm-none-eabi-size -A "$elf" | awk '$1 ~ /^\.(text|data|bss|vectors)/ {print "  " $1, $2, "bytes"}'
core_text=$(arm-none-eabi-size -t build/cortex-m4/runtime/libtdgr_runtime_core.a | awk 'END {print $1}')
echo "  of the image's .text, the core library's objects hold at most $core_text bytes (before --gc-sections)"

if command -v qemu-system-arm >/dev/null; then
  echo "== firmware on qemu-system-arm (mps2-an386, Cortex-M4F)"
  rm -f "$out/firmware.txt"
  timeout 120 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
    -chardev file,id=semihosting,path="$out/firmware.txt" \
    -semihosting-config enable=on,target=native,chardev=semihosting -kernel "$elf"
  head -n 1 "$out/firmware.txt"
  if cmp -s "$out/firmware.txt" "$out/host.txt"; then
    echo "firmware and host: the same $(grep -c '^step' "$out/host.txt") actions, bit for bit"
  else
    diff "$out/host.txt" "$out/firmware.txt" | head -n 10
    echo "embedded-example: error: the firmware's actions differ from the host's" >&2
    exit 1
  fi
else
  echo "== qemu-system-arm not installed: the firmware was linked and checked, not run"
fi
