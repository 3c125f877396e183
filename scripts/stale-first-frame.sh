#!/usr/bin/env bash
# Does a policy lose a task to Meta-World's stale first frame? Runs an exported policy on one task with
# --reset-obs metaworld for N = 1, 2, 3, 5 episodes from each of SEEDS seeds (default 20): episode 1 starts
# from the construction-time frame, every later one from the previous episode's last frame. The mean
# success per N, and the same with fresh starts, tell a stale frame from the task itself.
#   scripts/stale-first-frame.sh RUN TASK      (RUN/export/policy.tdgrp; TDGR_RUN the runtime binary)
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -eq 2 ] || { echo "usage: scripts/stale-first-frame.sh RUN TASK" >&2; exit 2; }
policy="$1/export/policy.tdgrp"
[ -f "$policy" ] || { echo "stale-first-frame.sh: $policy: no such file (tdgr export --run $1)" >&2; exit 1; }
bin="${TDGR_RUN:-build/release/runtime/tdgr-run}"
seeds="${SEEDS:-20}"
printf '%-10s %s\n' "mode" "mean success over $seeds seeds, for N = 1 2 3 5 episodes"
for mode in metaworld fresh; do
  line="$mode"
  for n in 1 2 3 5; do
    total=0
    for s in $(seq 1 "$seeds"); do
      r=$("$bin" --model "$policy" --tasks "$2" --episodes "$n" --seed "$s" --reset-obs "$mode" 2>/dev/null |
        awk -v t="$2" '$1 == t {print $2; exit}')
      [ -n "$r" ] || { echo "stale-first-frame.sh: tdgr-run printed no row for $2" >&2; exit 1; }
      total=$(awk -v a="$total" -v b="$r" 'BEGIN {print a + b}')
    done
    line="$line $(awk -v a="$total" -v n="$seeds" 'BEGIN {printf "%.3f", a / n}')"
  done
  echo "$line"
done
