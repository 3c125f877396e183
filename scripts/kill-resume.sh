#!/usr/bin/env bash
# Kills t-DGR smoke runs with SIGKILL at KILLS random moments (checkpoint and metrics writes included),
# resuming after each, and checks that every killed run ends as an uninterrupted run of the same seed and
# thread count: the same metrics.json (timings and memory aside) and the same exported policy actions
# (tdgr-policy-eval). When a killed run completes before all kills are spent, the next starts afresh.
# Prints one line per kill and per run and a verdict; exit 1 when any differs.
#   scripts/kill-resume.sh [KILLS, default 50] [BUILD, default build/release]
set -euo pipefail
cd "$(dirname "$0")/.."
kills="${1:-50}"
build="${2:-build/release}"
tdgr="$build/trainer/tdgr"
eval_bin="$build/runtime/tdgr-policy-eval"
out="$build/kill-resume"
rm -rf "$out" && mkdir -p "$out"
"$tdgr" collect --out "$out/demos.tdgrd" --per-task 2 --seed 1 >/dev/null
args=(--preset smoke --method tdgr --data "$out/demos.tdgrd" --seed 3 --threads 1)

start=$(date +%s.%N)
"$tdgr" train "${args[@]}" --out "$out/whole" >/dev/null 2>&1
whole_s=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
echo "uninterrupted run: ${whole_s} s"

# The run in $1: started, or resumed once it has a checkpoint, in the background ($pid).
attempt() {
  if [ -n "$(ls -A "$1/checkpoints" 2>/dev/null)" ]; then
    "$tdgr" train --resume --out "$1" >>"$1.log" 2>&1 &
  else
    "$tdgr" train "${args[@]}" --out "$1" >>"$1.log" 2>&1 &
  fi
  pid=$!
}

# Whether run $1 ended as the uninterrupted one.
same_as_whole() {
  python3 - "$out/whole/metrics.json" "$1/metrics.json" <<'PY' || return 1
import json, sys
def comparable(p):
    m = json.load(open(p))
    for k in ("timing_s", "peak_rss_bytes", "per_stage_peak_rss_bytes", "per_stage_learning_peak_rss_bytes",
              "per_stage_start_rss_bytes"):
        m.pop(k, None)
    return m
a, b = comparable(sys.argv[1]), comparable(sys.argv[2])
diff = [k for k in sorted(set(a) | set(b)) if a.get(k) != b.get(k)]
print("  metrics.json: identical" if not diff else "  metrics.json: DIFFERENT in " + ", ".join(diff))
sys.exit(1 if diff else 0)
PY
  if cmp -s <("$eval_bin" "$out/whole/export/policy.tdgrp") <("$eval_bin" "$1/export/policy.tdgrp"); then
    echo "  exported policy: identical actions"
  else
    echo "  exported policy: DIFFERENT actions"
    return 1
  fi
}

RANDOM=7
done_kills=0 runs=0 bad=0
while [ "$done_kills" -lt "$kills" ]; do
  runs=$((runs + 1))
  run="$out/killed-$runs"
  while [ "$done_kills" -lt "$kills" ]; do
    attempt "$run"
    # A random moment within a fifth of a run's length.
    wait_s=$(awk -v t="$whole_s" -v r="$RANDOM" 'BEGIN { printf "%.3f", t / 5 * r / 32767 }')
    sleep "$wait_s"
    if kill -9 "$pid" 2>/dev/null; then
      wait "$pid" 2>/dev/null || true
      done_kills=$((done_kills + 1))
      stages=$(ls "$run/checkpoints" 2>/dev/null | grep -c 'tdgrc$' || true)
      temps=$(ls "$run" "$run/checkpoints" 2>/dev/null | grep -c '\.tmp\.' || true)
      echo "kill $done_kills (run $runs) after ${wait_s} s: $stages checkpoints, $temps temporary files left"
    else
      wait "$pid" || { echo "run $runs failed (see $run.log)"; exit 1; }
      break  # it finished before this kill
    fi
  done
  attempt "$run"
  wait "$pid" || { echo "run $runs: the final resume failed (see $run.log)"; exit 1; }
  echo "run $runs complete:"
  same_as_whole "$run" || bad=$((bad + 1))
done
if [ "$bad" = 0 ]; then
  echo "verdict: $done_kills kills over $runs runs, every run resumed bit-identically"
else
  echo "verdict: $bad of $runs runs DIFFERENT"
  exit 1
fi
