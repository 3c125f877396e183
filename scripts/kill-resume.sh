#!/usr/bin/env bash
# Kills a t-DGR smoke run with SIGKILL at KILLS random moments (checkpoint and metrics writes included),
# resuming after each, and checks that it ends as an uninterrupted run of the same seed and thread count:
# the same metrics.json (timings and memory aside) and the same exported policy actions
# (tdgr-policy-eval). Prints one line per kill and a verdict; exit 1 when they differ.
#   scripts/kill-resume.sh [KILLS, default 50] [BUILD, default build/release]
set -euo pipefail
cd "$(dirname "$0")/.."
kills="${1:-50}"
build="${2:-build/release}"
tdgr="$build/trainer/tdgr"
out="$build/kill-resume"
rm -rf "$out" && mkdir -p "$out"
"$tdgr" collect --out "$out/demos.tdgrd" --per-task 2 --seed 1 >/dev/null
args=(--preset smoke --method tdgr --data "$out/demos.tdgrd" --seed 3 --threads 1)

start=$(date +%s.%N)
"$tdgr" train "${args[@]}" --out "$out/whole" >/dev/null 2>&1
whole_s=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
echo "uninterrupted run: ${whole_s} s"

attempt() {  # one start or resume of the killed run, in the background; prints its pid
  if [ -n "$(ls -A "$out/killed/checkpoints" 2>/dev/null)" ]; then
    "$tdgr" train --resume --out "$out/killed" >>"$out/killed.log" 2>&1 &
  else
    "$tdgr" train "${args[@]}" --out "$out/killed" >>"$out/killed.log" 2>&1 &
  fi
  echo $!
}
RANDOM=7
for k in $(seq 1 "$kills"); do
  pid=$(attempt)
  # A random moment within the first fifth of a run's length (so that 50 kills cover the whole run).
  wait_s=$(awk -v t="$whole_s" -v r="$RANDOM" 'BEGIN { printf "%.3f", t / 5 * r / 32767 }')
  sleep "$wait_s"
  if kill -9 "$pid" 2>/dev/null; then
    wait "$pid" 2>/dev/null || true
    stages=$(ls "$out/killed/checkpoints" 2>/dev/null | grep -c 'tdgrc$' || true)
    temps=$(ls "$out/killed" "$out/killed/checkpoints" 2>/dev/null | grep -c '\.tmp\.' || true)
    echo "kill $k after ${wait_s} s: $stages checkpoints, $temps temporary files left"
  else
    wait "$pid" || { echo "kill $k: the run had failed before the kill (see $out/killed.log)"; exit 1; }
    echo "kill $k: the run had already finished"
    break
  fi
done
pid=$(attempt)
wait "$pid" || { echo "the final resume failed (see $out/killed.log)"; exit 1; }

same=1
python3 - "$out/whole/metrics.json" "$out/killed/metrics.json" <<'PY' || same=0
import json, sys
def comparable(p):
    m = json.load(open(p))
    for k in ("timing_s", "peak_rss_bytes", "per_stage_peak_rss_bytes", "run_dir", "out_dir"):
        m.pop(k, None)
    return m
a, b = comparable(sys.argv[1]), comparable(sys.argv[2])
diff = [k for k in sorted(set(a) | set(b)) if a.get(k) != b.get(k)]
print("metrics.json: identical" if not diff else "metrics.json: DIFFERENT in " + ", ".join(diff))
sys.exit(1 if diff else 0)
PY
eval_bin="$build/runtime/tdgr-policy-eval"
if cmp -s <("$eval_bin" "$out/whole/export/policy.tdgrp") <("$eval_bin" "$out/killed/export/policy.tdgrp"); then
  echo "exported policy: identical actions"
else
  echo "exported policy: DIFFERENT actions"
  same=0
fi
[ "$same" = 1 ] && echo "verdict: $kills kills, resumed bit-identically" || { echo "verdict: DIFFERENT"; exit 1; }
