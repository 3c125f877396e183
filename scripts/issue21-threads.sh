#!/usr/bin/env bash
# Issue 21's speed-up of whole runs by thread count: CW10 t-DGR, seed 1, on the calibrated scenes'
# demonstrations (scripts/issue20-experiments.sh makes them and the 2-thread default run
# runs/tdgr20-s1), at the quick preset on 1, 2 and 4 threads and at the default preset on 1. Every run
# of a preset must give the same numbers (the splits are bit-identical); the table prints each run's
# wall time and whether its success matrix and exported policy and generator (exported under one name,
# so only the weights can differ) equal the first one's. Run it on an
# otherwise idle machine: wall time is the measure. PARTS="quick quick-one-core quick-shards default"
# picks (the default: quick and default); quick-one-core is --threads 1 under taskset on one CPU,
# quick-shards the quick runs with --gen-shards 2 (compared with each other).
set -euo pipefail
cd "$(dirname "$0")/.."
data=runs/cw10-r3.tdgrd
[ -f "$data" ] || { echo "issue21-threads.sh: $data missing (run scripts/issue20-experiments.sh first)" >&2; exit 1; }
D="--data $data --benchmark cw10 --method tdgr --seed 1"
parts="${PARTS:-quick default}"
runs=()
for part in $parts; do
  case "$part" in
    quick)
      for t in ${QUICK_THREADS:-1 2 4}; do
        scripts/experiment.sh runs/q21-t$t --preset quick --threads "$t" $D
        runs+=("runs/q21-t$t")
      done ;;
    quick-one-core)  # --threads 1 still trains the learner and the generator side by side: one core
      taskset -c 0 scripts/experiment.sh runs/q21-t1-core1 --preset quick --threads 1 $D
      runs+=(runs/q21-t1-core1) ;;
    quick-shards)  # --gen-shards 2: other numbers (the sums' order), the same for 1 and 2 threads
      for t in ${QUICK_THREADS:-1 2 4}; do
        scripts/experiment.sh runs/q21-t$t-sh2 --preset quick --threads "$t" --gen-shards 2 $D
        runs+=("runs/q21-t$t-sh2")
      done ;;
    default)
      scripts/experiment.sh runs/tdgr20-t1-s1 --preset default --threads 1 $D
      runs+=(runs/tdgr20-s1 runs/tdgr20-t1-s1) ;;
    *) echo "issue21-threads.sh: unknown part '$part' (expected quick, quick-one-core, quick-shards or default)" >&2; exit 1 ;;
  esac
done
# Each run exported through one link name, so the files' provenance (the run's path) is the same and
# the bytes compare the weights: RUN/export-same-name/.
cmp_dir="$(mktemp -d)"
trap 'rm -rf "$cmp_dir"' EXIT
for r in "${runs[@]}"; do
  ln -sfn "$PWD/$r" "$cmp_dir/run"
  build/release/trainer/tdgr export --run "$cmp_dir/run" --out "$PWD/$r/export-same-name" > /dev/null
done
python3 - "${runs[@]}" <<'PY'
import hashlib, json, os, sys
first = {}
print(f"{'run':<22} {'preset':<10} {'threads':>7} {'wall s':>8} {'learner s':>9} {'generator s':>11} {'success':>8}  same as first")
for run in sys.argv[1:]:
    m = json.load(open(os.path.join(run, "metrics.json")))
    c = json.load(open(os.path.join(run, "config.json")))
    shards = c.get("replay", {}).get("gen_shards", 1)
    preset = c.get("preset", "?") + ("" if shards == 1 else f"/sh{shards}")
    digest = [hashlib.sha256(open(os.path.join(run, "export-same-name", f), "rb").read()).hexdigest()
              for f in ("policy.tdgrp", "generator.tdgrg")]
    key = (json.dumps(m["success_matrix"]), digest)
    same = first.setdefault(preset, key) == key
    t = m["timing_s"]
    print(f"{run:<22} {preset:<10} {c['threads']:>7} {t['total']:>8.0f} {t['learner']:>9.0f} {t['generator']:>11.0f} "
          f"{100 * m['average_success']:>7.1f}%  {'yes' if same else 'NO'}")
PY
