#!/usr/bin/env bash
# Every figure of the README's performance tables, rerun in one command (issue 21), the peers side by
# side in the same run: one Markdown report, each section with the command that made it and the load
# while it ran. The machine is shared: stop other jobs first (a training run: kill -STOP PID), and
# compare only figures from one report.
#   scripts/bench-report.sh [BUILD] [RUN_DIR] [OUT.md]
# BUILD (default build/release, a Release build with TDGR_NATIVE) holds the benches and tdgr; RUN_DIR, a
# finished CW10 run, gives the control-loop latency table (its exports) and the scaling projection (its
# progress.jsonl); without it those two sections are skipped. ROUNDS (default 2) alternating rounds per
# peer comparison; EPISODES (default 5) per task for the environment and the loop; FULL=1 adds the
# quarter and paper U-net layouts to the peer table (the paper layout's peer alone takes minutes).
# The first run may install Debian's torch for the peers (needs root). Never run by CI.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build/release}"
run="${2:-}"
out="${3:-bench-report.md}"
rounds="${ROUNDS:-2}"
episodes="${EPISODES:-5}"
for b in tdgr_bench_learner tdgr_bench_unet tdgr_bench_policy tdgr_bench_env; do
  [ -x "$build/bench/$b" ] || { echo "bench-report.sh: $build/bench/$b is missing (cmake --build $build)" >&2; exit 1; }
done
[ -z "$run" ] || [ -f "$run/metrics.json" ] || { echo "bench-report.sh: $run: no metrics.json (a finished run?)" >&2; exit 1; }

tmp="$(mktemp "$out.XXXXXX")"  # written whole, then renamed: never a half-written report
trap 'rm -f "$tmp"' EXIT
load() { echo "load average $(cut -d' ' -f1-3 /proc/loadavg)"; }
section() {  # section TITLE COMMAND...: runs COMMAND, its output as a block under TITLE
  local title="$1"; shift
  echo "[bench-report] $title: $*" >&2
  {
    echo; echo "## $title"; echo
    echo "\`$*\` ($(load) before)"; echo
    echo '```'
  } >> "$tmp"
  if "$@" >> "$tmp" 2>&1; then :; else echo "(exit status $?)" >> "$tmp"; fi
  echo '```' >> "$tmp"
}

{
  echo "# tdgr benchmark report"
  echo
  echo "$(date -u '+%Y-%m-%d %H:%M UTC'), $(nproc) CPUs ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'))"
  echo
  echo '```'
  "$build/trainer/tdgr" --version
  echo '```'
} > "$tmp"

section "Learner: training steps/s against PyTorch, 1 and 2 threads" bench/learner_vs_torch.sh "$build" "$rounds"
configs=small
[ "${FULL:-0}" = 1 ] && configs=small,quarter,paper
section "U-net: training and denoising against PyTorch ($configs)" env CONFIGS="$configs" bench/unet_vs_torch.sh "$build" "$rounds"
for t in 1 2; do  # the README's team table: every layout, one and two threads
  section "U-net training and one denoiser evaluation on $t thread(s) (a team)" \
    "$build/bench/tdgr_bench_unet" --no-sampling --train-threads "$t"
done
section "Policy inference: batch 1, hot and cold, against the memory floor and PyTorch" "$build/bench/tdgr_bench_policy" --torch
section "Physics: environment steps/s per task, one core, the expert acting" "$build/bench/tdgr_bench_env" "$episodes"
if [ -n "$run" ]; then
  section "Control loop latency ($run)" bench/loop_latency.sh "$run" "$episodes" "$build"
  section "Scaling projection to 64 threads ($run; a model)" python3 scripts/scaling-projection.py "$run"
fi
chmod 644 "$tmp"  # mktemp made it private
mv -f "$tmp" "$out"
trap - EXIT
echo "bench-report.sh: wrote $out" >&2
