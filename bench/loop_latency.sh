#!/usr/bin/env bash
# The control loop's latency table (issue 21): tdgr-run on an exported policy, back to back and paced
# (--realtime: pinned, memory locked and pre-faulted, one warm-up episode per task), with and without
# reading the weights into the caches before each tick, for the float and the int8 export of one run.
# Each line: the policy step (observation -> action) over every step of EPISODES episodes of the ten
# tasks, the median over tasks of their p50 and p99, and the largest max; then the platform's own
# jitter at that length (tdgr-run's probe). SCHED_FIFO needs root or CAP_SYS_NICE (else its line says
# so and the loop runs unprivileged). Run it on an otherwise idle machine, and again under load; never
# run by CI.
#   bench/loop_latency.sh RUN_DIR [EPISODES] [TDGR_BUILD]
set -euo pipefail
run="$1"; episodes="${2:-5}"; build="${3:-build/release}"
tdgr="$build/trainer/tdgr"; tdgr_run="$build/runtime/tdgr-run"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$tdgr" export --run "$run" --out "$work/float" >/dev/null
"$tdgr" export --run "$run" --out "$work/int8" --int8 >/dev/null
summarise() {  # tdgr-run's output -> "p50 p99 max p99/p50 | probe"
  python3 -c '
import re, statistics, sys
text = sys.stdin.read()
rows = re.findall(r"^(\S+)\s+(\d+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s+(\d+)$",
                  text.split("latency (us)")[1], re.M)
p50 = statistics.median(float(r[2]) for r in rows)
p99 = statistics.median(float(r[3]) for r in rows)
mx = max(float(r[5]) for r in rows)
probe = re.search(r"jitter at (\d+) us.*p50 ([\d.]+), p99 ([\d.]+) \(([\d.]+)x p50\), max ([\d.]+)", text)
tail = f"{probe.group(4)}x (max {probe.group(5)})" if probe else "-"
print(f"{p50:8.1f} {p99:8.1f} {p99 / p50:8.2f} {mx:9.1f}   {tail}")'
}
printf "%-7s %-34s %8s %8s %8s %9s   %s\n" weights loop p50 p99 p99/p50 max "platform p99/p50 at p50"
for w in float int8; do
  for mode in "back to back|" "realtime, cold weights|--realtime --no-warm" "realtime, weights read before the tick|--realtime" \
    "the same under SCHED_FIFO 50|--realtime --fifo 50"; do
    label="${mode%%|*}"; flags="${mode#*|}"
    # shellcheck disable=SC2086
    out="$("$tdgr_run" --model "$work/$w/policy.tdgrp" --tasks cw10 --episodes "$episodes" $flags --allow-faults)"
    printf "%-7s %-34s %s\n" "$w" "$label" "$(summarise <<<"$out")"
  done
done
