#!/usr/bin/env bash
# CW10 t-DGR on the calibrated scenes with the spread anchor (`--replay-spread anchor`, the default
# preset's since it was added), seeds in pairs: each run on --threads 1 beside the other (the results
# are those of any thread count, to the bit; about 30 minutes a pair on 2 cores), then each final
# policy exported and run by tdgr-run with Meta-World's first observations into
# RUN/tdgr-run-metaworld.txt. Resumable (scripts/experiment.sh pins the binary). SEEDS="1 3" picks seeds.
#   tdgr report runs/tdgra-s*   (beside runs/tdgr20-s*: the same seeds and data, --replay-spread free)
set -euo pipefail
cd "$(dirname "$0")/.."
tdgr=build/release/trainer/tdgr
run_bin=build/release/runtime/tdgr-run
data=runs/cw10-r3.tdgrd
[ -f "$data" ] || "$tdgr" collect --out "$data" --per-task 100 --seed 1
one() {
  local s="$1" run="runs/${PREFIX:-tdgra}-s$1"
  scripts/experiment.sh "$run" --method tdgr --seed "$s" --data "$data" --preset default --benchmark cw10 \
    --threads "${THREADS:-1}" ${EXTRA:-} > "runs/${PREFIX:-tdgra}-s$s.log" 2>&1
  [ -f "$run/export/policy.tdgrp" ] || "$tdgr" export --run "$run" > /dev/null
  local out="$run/tdgr-run-metaworld.txt"
  [ -s "$out" ] || { "$run_bin" --model "$run/export/policy.tdgrp" --tasks cw10 --episodes 100 \
    --reset-obs metaworld > "$out.tmp.$$" && mv -f "$out.tmp.$$" "$out"; }
}
set -- ${SEEDS:-1 3 2 4 5}
while [ $# -gt 0 ]; do
  one "$1" &
  first=$!
  if [ $# -gt 1 ]; then one "$2"; shift; fi
  wait "$first"
  shift
done
