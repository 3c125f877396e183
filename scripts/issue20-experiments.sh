#!/usr/bin/env bash
# The runs of the README's "CW10 on the calibrated scenes" (issue 20): the demonstrations collected in
# the shipped (calibrated) scenes, their drift against the reference, then t-DGR and multitask on the
# default preset, 3 seeds each, and each final policy exported and run by tdgr-run with both
# first-observation modes. Resumable: a finished run is skipped, a stopped one resumed
# (scripts/experiment.sh pins the binary each used). About 25-45 minutes a t-DGR run on 2 cores,
# 5 minutes a multitask run. STEP=tdgr|multitask|fresh picks one part, SEEDS="1 2" some seeds; fresh
# (not in the default set) is t-DGR on demonstrations collected and evaluated with fresh first
# observations, the diagnostic beside Meta-World's (the default).
set -euo pipefail
cd "$(dirname "$0")/.."
tdgr=build/release/trainer/tdgr
run_bin=build/release/runtime/tdgr-run
data=runs/cw10-r3.tdgrd
[ -f "$data" ] || "$tdgr" collect --out "$data" --per-task 100 --seed 1
[ -f runs/cw10-r3.compare.txt ] || "$tdgr" data-info --compare "$data" > runs/cw10-r3.compare.txt
D="--data $data --preset default --benchmark cw10"
step="${STEP:-all}"
want() { [ "$step" = all ] || [ "$step" = "$1" ]; }

# The exported policy in the runtime, fresh and Meta-World first observations: RUN/tdgr-run-MODE.txt.
runtime_check() {
  local run="$1"
  [ -f "$run/export/policy.tdgrp" ] || "$tdgr" export --run "$run"
  for mode in fresh metaworld; do
    local out="$run/tdgr-run-$mode.txt"
    [ -s "$out" ] && continue
    "$run_bin" --model "$run/export/policy.tdgrp" --tasks cw10 --episodes 100 --reset-obs "$mode" \
      > "$out.tmp.$$" && mv -f "$out.tmp.$$" "$out"
  done
}

if want multitask; then
  for s in ${SEEDS:-1 2 3}; do
    scripts/experiment.sh runs/mt20-s$s --method multitask --seed "$s" $D
    runtime_check runs/mt20-s$s
  done
fi
if want tdgr; then
  for s in ${SEEDS:-1 2 3}; do
    # made before the spread anchor: --replay-spread free is what their binary did
    scripts/experiment.sh runs/tdgr20-s$s --method tdgr --seed "$s" $D --replay-spread free
    runtime_check runs/tdgr20-s$s
  done
fi
if [ "$step" = fresh ]; then
  fresh=runs/cw10-r3-fresh.tdgrd
  [ -f "$fresh" ] || "$tdgr" collect --out "$fresh" --per-task 100 --seed 1 --reset-obs fresh
  for s in ${SEEDS:-1}; do
    scripts/experiment.sh runs/tdgr20fresh-s$s --method tdgr --seed "$s" --reset-obs fresh --replay-spread free \
      --data "$fresh" --preset default --benchmark cw10
    runtime_check runs/tdgr20fresh-s$s
  done
fi
