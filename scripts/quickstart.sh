#!/usr/bin/env bash
# Sets up, builds and runs the main job. Today that is: the CLIs, expert demonstrations for the ten
# CW10 tasks, and the experts driven through the runtime's control loop. Training, evaluation, export
# and running the exported policy join this script as they land.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh release
bin=build/release
out="${TDGR_OUT:-runs/quickstart}"
mkdir -p "$out"
"$bin/trainer/tdgr" --version
"$bin/trainer/tdgr" --help
"$bin/runtime/tdgr-run" --help
echo "== collect: 100 expert demonstrations per CW10 task"
"$bin/trainer/tdgr" collect --out "$out/cw10.tdgrd" --per-task 100 --seed 1
"$bin/trainer/tdgr" data-info "$out/cw10.tdgrd"
echo "== runtime: the experts through the control loop, 100 fresh episodes per task"
"$bin/runtime/tdgr-run" --tasks cw10 --controller expert --episodes 100
