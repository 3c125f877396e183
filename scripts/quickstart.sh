#!/usr/bin/env bash
# Sets up, builds and runs the main job: expert demonstrations for the ten CW10 tasks, the experts
# through the runtime's control loop, the CW10 protocol with t-DGR (train and evaluate after every
# stage), the export of the final policy and generator, and the exported policy in the runtime.
# TDGR_PRESET (default: default) and TDGR_METHOD (default: tdgr) choose the run; TDGR_OUT the folder.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh release
bin=build/release
out="${TDGR_OUT:-runs/quickstart}"
preset="${TDGR_PRESET:-default}"
method="${TDGR_METHOD:-tdgr}"
mkdir -p "$out"
"$bin/trainer/tdgr" --version
"$bin/trainer/tdgr" --help
"$bin/runtime/tdgr-run" --help
echo "== collect: 100 expert demonstrations per CW10 task"
"$bin/trainer/tdgr" collect --out "$out/cw10.tdgrd" --per-task 100 --seed 1
"$bin/trainer/tdgr" data-info "$out/cw10.tdgrd"
echo "== runtime: the experts through the control loop, 100 fresh episodes per task"
"$bin/runtime/tdgr-run" --tasks cw10 --controller expert --episodes 100
echo "== train: CW10, $method, preset $preset (resumes if interrupted)"
run="$out/cw10-$method-$preset"
if [ -d "$run/checkpoints" ] && [ -n "$(ls -A "$run/checkpoints" 2>/dev/null)" ]; then
  "$bin/trainer/tdgr" train --resume --out "$run"
else
  "$bin/trainer/tdgr" train --benchmark cw10 --method "$method" --preset "$preset" --seed 1 \
    --data "$out/cw10.tdgrd" --out "$run"
fi
echo "== export: the final policy and generator as verified FlatBuffers"
"$bin/trainer/tdgr" export --run "$run"
"$bin/runtime/tdgr-run" inspect "$run/export/policy.tdgrp"
echo "== runtime: the exported policy in the fixed-memory control loop, 100 episodes per task"
"$bin/runtime/tdgr-run" --model "$run/export/policy.tdgrp" --tasks cw10 --episodes 100
