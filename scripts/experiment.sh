#!/usr/bin/env bash
# Runs (or resumes, or skips when complete) one training run with a pinned binary, so that a reported
# number names the binary that made it:
#   scripts/experiment.sh OUT_DIR [tdgr train flags...]
# The binary is $TDGR_BIN (default build/release/trainer/tdgr); it is copied once per commit it was
# built from (`tdgr --version`) to runs/bin/COMMIT/tdgr and that copy runs, so rebuilding while a run
# is going changes nothing.
# `tdgr report` then reads the runs' folders; metrics.json's "binary" names the commit.
set -euo pipefail
cd "$(dirname "$0")/.."
out="$1"
shift
src="${TDGR_BIN:-build/release/trainer/tdgr}"
commit="$("$src" --version | awk '$1 == "commit" {print $2}')"
[ -n "$commit" ] || { echo "experiment.sh: $src --version names no commit" >&2; exit 1; }
bin="runs/bin/$commit/tdgr"
if [ ! -x "$bin" ]; then
  mkdir -p "runs/bin/$commit"
  # Several runs may pin at once: the first link wins and nobody replaces a file another run is
  # executing (a replaced one shows as "(deleted)", unhashed, in that run's metrics.json "binary").
  cp "$src" "$bin.tmp.$$" && { ln "$bin.tmp.$$" "$bin" 2>/dev/null || true; } && rm -f "$bin.tmp.$$"
fi
if [ -f "$out/metrics.json" ] && grep -q '"complete": *true' "$out/metrics.json"; then
  echo "$out: complete"
  exit 0
fi
if [ -d "$out/checkpoints" ] && [ -n "$(ls -A "$out/checkpoints" 2>/dev/null)" ]; then
  exec "$bin" train --resume --out "$out"
fi
exec "$bin" train --out "$out" "$@"
