#!/usr/bin/env bash
# Collects demonstrations in a variant of the scenes and prints them beside the reference data and Meta-World's
# original scenes (`tdgr data-info --compare`): the fast loop of issue 20's contact and tracking calibration
# (about 6 s for 30 demonstrations of each of the ten tasks). The variant is a copy of models/ with sed edits;
# the binary reads it through TDGR_MODELS_DIR, so models/ (and runs that read it) are left alone.
#   scripts/scene-variant.sh NAME [FILE 'SED' ...]
#   e.g. scripts/scene-variant.sh no-margin hammer.xml 's/ margin="0.003"//'
# N (default 30) demonstrations a task, TASKS (comma-separated) to collect fewer tasks, TDGR_BIN the binary,
# OUT_ROOT (default /tmp/tdgr-scenes) where the variants go.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: scripts/scene-variant.sh NAME [FILE 'SED' ...]" >&2; exit 2; }
name="$1"; shift
tdgr="${TDGR_BIN:-build/release/trainer/tdgr}"
dir="${OUT_ROOT:-/tmp/tdgr-scenes}/$name"
rm -rf "$dir"; mkdir -p "$(dirname "$dir")"; cp -r models "$dir"
while [ $# -gt 0 ]; do
  [ $# -ge 2 ] || { echo "scene-variant: error: '$1' has no sed expression" >&2; exit 2; }
  [ -f "$dir/$1" ] || { echo "scene-variant: error: models/$1 does not exist" >&2; exit 2; }
  before="$(cksum < "$dir/$1")"
  sed -i -e "$2" "$dir/$1"
  [ "$(cksum < "$dir/$1")" != "$before" ] || { echo "scene-variant: error: '$2' changed nothing in $1" >&2; exit 2; }
  shift 2
done
TDGR_MODELS_DIR="$dir" "$tdgr" collect --out "$dir/demos.tdgrd" --per-task "${N:-30}" --seed 1 --threads 1 \
  ${TASKS:+--tasks ${TASKS//,/ }} > "$dir/collect.log" 2>&1
# the experts' success: kept of attempts, per task
grep " done: " "$dir/collect.log" | awk '{printf "%s %s/%s  ", $1, $3, $5} END {print ""}'
TDGR_MODELS_DIR="$dir" "$tdgr" data-info "$dir/demos.tdgrd" --compare | sed -n '/^  task  /,$p'
