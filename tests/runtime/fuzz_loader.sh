#!/usr/bin/env bash
# Fuzz the runtime's model loaders with libFuzzer (clang 14), AddressSanitizer and UBSan, in a build of its
# own (build/fuzz). Usage: tests/runtime/fuzz_loader.sh [SECONDS, default 60] [extra libFuzzer flags].
# New inputs go to build/fuzz/corpus; copy the interesting ones into tests/runtime/fuzz_corpus/ (replayed
# by the CI test runtime/test_fuzz_corpus.cpp). Never run by CI.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds="${1:-60}"; shift || true
san="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
cmake -S . -B build/fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTDGR_NATIVE=OFF \
  -DTDGR_FUZZ=ON -DCMAKE_CXX_FLAGS="$san" >/dev/null
nice -n 10 cmake --build build/fuzz --target tdgr_fuzz_loader -j1
mkdir -p build/fuzz/corpus
build/fuzz/tests/tdgr_fuzz_loader -max_total_time="$seconds" -max_len=65536 "$@" build/fuzz/corpus tests/runtime/fuzz_corpus
