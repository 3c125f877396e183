#!/usr/bin/env bash
# Sets up, builds and runs the test suite: the release build with warnings as errors, then the
# AddressSanitizer + UndefinedBehaviorSanitizer build. Every label but `slow` runs.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
for preset in ci asan; do
  echo "== $preset: build"
  bash scripts/build.sh "$preset"
  echo "== $preset: test"
  ctest --preset "$preset"
done
