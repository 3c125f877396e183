#!/usr/bin/env bash
# Sets up, builds and runs the test suite: the release build with warnings as errors, the
# AddressSanitizer + UndefinedBehaviorSanitizer build, and the runtime core cross-built for aarch64 and
# for 32-bit Arm (armhf, where long and size_t are 32 bits) with its tests under qemu (about a minute
# each). Every label but `slow` runs. Then the embedded user's path (scripts/embedded-example.sh): tdgr
# installed and consumed by examples/embedded through find_package, pkg-config and add_subdirectory, and
# the core linked as Cortex-M4F firmware, checked for allocators and run under qemu-system-arm.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --cross --embedded
stage_start=$SECONDS
stage_done() { echo "== $1: $((SECONDS - stage_start)) s"; stage_start=$SECONDS; }
for preset in ci asan aarch64 armhf; do
  echo "== $preset: build"
  bash scripts/build.sh "$preset"
  stage_done "$preset build"
  echo "== $preset: test"
  ctest --preset "$preset"
  stage_done "$preset test"
  if [ "$preset" = ci ]; then
    echo "== embedded example (installed package, firmware under qemu)"
    bash scripts/embedded-example.sh build/ci
    stage_done "embedded example"
  fi
done
