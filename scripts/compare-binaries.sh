#!/usr/bin/env bash
# Behaviour unchanged? Runs the smoke preset of every method (and of the settings that choose other code)
# with two tdgr binaries and compares what they wrote: config.json, the figure and the policy export byte
# for byte, metrics.json (its keys in their order) without the fields that measure time, memory or name the
# binary, and what `tdgr report` prints about the run less its time and memory columns.
#   scripts/compare-binaries.sh OLD_TDGR NEW_TDGR [DATA]
# EXTRA_FLAGS are added to every tdgr train (e.g. "--lr-schedule constant" to compare binaries whose
# smoke presets differ in that one value). THREADS (default 1) is every run's --threads; ONLY="tdgr dgr"
# keeps the named points alone (e.g. THREADS=2 ONLY="tdgr dgr" EXTRA_FLAGS="--unet quarter": the
# generator's thread team on a layout large enough to split); NEW_THREADS sets the new side's alone
# (one binary against itself: THREADS=1 NEW_THREADS=2). NEW_FIELDS="eval.reset_obs" leaves config.json
# fields that only the new binary writes out of the comparison.
set -euo pipefail
old="$1"; new="$2"; data="${3:-}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
[ -n "$data" ] || { data="$work/demos.tdgrd"; "$new" collect --out "$data" --per-task 4 --seed 1 >/dev/null; }
strip() {  # metrics.json less timing, memory and binary
  python3 -c '
import collections, json, sys
m = json.load(open(sys.argv[1]), object_pairs_hook=collections.OrderedDict)
for k in ("timing_s", "peak_rss_bytes", "per_stage_peak_rss_bytes", "per_stage_learning_peak_rss_bytes",
          "per_stage_start_rss_bytes", "binary"):
    m.pop(k, None)
print(json.dumps(m))' "$1"
}
status=0
# each point: a name and its method flags (every method, the GAN generator, the stored replays, PackNet's
# two evaluations)
points=(
  "finetune:--method finetune" "multitask:--method multitask" "single:--method single"
  "tdgr:--method tdgr" "dgr:--method dgr" "cril:--method cril" "oewc:--method oewc"
  "packnet:--method packnet" "packnet-whole:--method packnet --packnet-eval whole"
  "tdgr-gan:--method tdgr --generator gan" "cril-gan:--method cril --generator gan"
  "dgr-oracle:--method dgr --replay oracle" "tdgr-buffer:--method tdgr --replay buffer"
  "tdgr-ddpm-v:--method tdgr --sampler ddpm --diffusion-steps 20 --prediction v --window-norm none"
  "dgr-cw20:--method dgr --benchmark cw20" "tdgr-bb10:--method tdgr --benchmark bb10"
)
for point in "${points[@]}"; do
  method="${point%%:*}"
  flags="${point#*:}"
  if [ -n "${ONLY:-}" ] && [[ " $ONLY " != *" $method "* ]]; then continue; fi
  for side in old new; do
    bin="$old"; [ "$side" = new ] && bin="$new"
    threads="${THREADS:-1}"; [ "$side" = new ] && threads="${NEW_THREADS:-$threads}"
    # one folder name for both, as the export records it
    # shellcheck disable=SC2086  # flags are words
    "$bin" train --preset smoke $flags --seed 3 --threads "$threads" --data "$data" --quiet \
      ${EXTRA_FLAGS:-} --out "$work/run" >/dev/null
    "$bin" export --run "$work/run" >/dev/null
    mv "$work/run" "$work/$method-$side"
  done
  same=yes
  config() {  # config.json, less the thread count when the sides' differ (it only sets the speed) and
    # less the fields named in NEW_FIELDS (dotted, e.g. "eval.reset_obs": a setting the old binary lacks)
    drop="${NEW_FIELDS:-}"; [ -n "${NEW_THREADS:-}" ] && drop="$drop threads"
    python3 -c '
import collections, json, sys
c = json.load(open(sys.argv[1]), object_pairs_hook=collections.OrderedDict)
for path in sys.argv[2].split():
    *parents, leaf = path.split(".")
    d = c
    for p in parents: d = d.get(p, {})
    d.pop(leaf, None)
print(json.dumps(c))' "$1" "$drop"
  }
  [ "$(config "$work/$method-old/config.json")" = "$(config "$work/$method-new/config.json")" ] ||
    same="no (config.json)"
  [ "$(strip "$work/$method-old/metrics.json")" = "$(strip "$work/$method-new/metrics.json")" ] ||
    same="no (metrics.json)"
  report() { "$1" report "$2" | cut -d'|' -f2-5; }
  [ "$(report "$old" "$work/$method-old")" = "$(report "$new" "$work/$method-new")" ] || same="no (report)"
  for f in "$work/$method-old/"*.svg "$work/$method-old/export/"*; do
    [ -e "$f" ] || continue
    cmp -s "$f" "${f/$method-old/$method-new}" || same="no ($(basename "$f"))"
  done
  echo "$method: identical: $same"
  [ "$same" = yes ] || status=1
done
exit $status
