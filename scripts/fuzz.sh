#!/usr/bin/env bash
# Fuzzes every loader with libFuzzer (clang 14), AddressSanitizer and UBSan, in a build of its own
# (build/fuzz): the model loaders (policy and generator, one target) and the trainer's dataset,
# checkpoint and config.json loaders. Each target starts from its corpus in the repository and runs for
# RUNS executions (default 10^7) or SECONDS (default 1800), whichever ends first; then one line a target:
# executions, speed, coverage (libFuzzer's cov: edges and ft: features), corpus size and findings.
#   scripts/fuzz.sh [TARGETS, default "loader dataset checkpoint config"] [RUNS] [SECONDS]
# New corpus inputs collect in build/fuzz/corpus/TARGET; copy the interesting ones into the
# repository's corpora (tests/runtime/fuzz_corpus/, tests/trainer/fuzz_corpus/KIND/), which CI replays.
set -euo pipefail
cd "$(dirname "$0")/.."
targets="${1:-loader dataset checkpoint config}"
runs="${2:-10000000}"
seconds="${3:-1800}"
san="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
cmake -S . -B build/fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTDGR_NATIVE=OFF \
  -DTDGR_FUZZ=ON -DCMAKE_CXX_FLAGS="$san" >/dev/null
for t in $targets; do nice -n 10 cmake --build build/fuzz --target "tdgr_fuzz_$t" -j2 >/dev/null; done
printf '%-11s %12s %9s %6s %7s %7s %s\n' target executions "exec/s" cov ft corpus findings
for t in $targets; do
  case "$t" in
    loader) seeds=tests/runtime/fuzz_corpus ;;
    *) seeds=tests/trainer/fuzz_corpus/$t ;;
  esac
  corpus="build/fuzz/corpus/$t" && mkdir -p "$corpus" "build/fuzz/findings/$t"
  log="build/fuzz/$t.log"
  rc=0
  build/fuzz/tests/tdgr_fuzz_$t -runs="$runs" -max_total_time="$seconds" -max_len=65536 -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="build/fuzz/findings/$t/" \
    "$corpus" "$seeds" >"$log" 2>&1 || rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | awk '{print $2}' | tail -1)
  speed=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | awk '{print $2}' | tail -1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(echo "$last" | grep -o 'cov: [0-9]*' | awk '{print $2}')
  ft=$(echo "$last" | grep -o 'ft: [0-9]*' | awk '{print $2}')
  found=$(ls "build/fuzz/findings/$t" | wc -l)
  printf '%-11s %12s %9s %6s %7s %7s %s\n' "$t" "${execs:-?}" "${speed:-?}" "${cov:-?}" "${ft:-?}" \
    "$(ls "$corpus" | wc -l)" "$found (exit $rc; log $log)"
done
