#!/usr/bin/env bash
# tdgr sweep through a real Slurm (scripts/slurm-local.sh's single-node cluster) against the same sweep
# run locally: a 3-seed smoke sweep of t-DGR
#   1. locally (tdgr sweep --jobs 2);
#   2. as a Slurm job array (tdgr sweep --slurm --submit); while they train, one task is requeued
#      (scontrol requeue: it runs again and resumes from its newest checkpoint) and one cancelled
#      (scancel); the rest finish, and writing and submitting the array again resubmits only the
#      cancelled one, which resumes too;
#   3. tdgr report over each sweep's folders: the same table (wall times and memory aside).
# Usage: scripts/slurm-smoke.sh [TDGR] [DIR]   (root; starts the local cluster if it is not up)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
tdgr="$(realpath "${1:-$here/../build/release/trainer/tdgr}")"
dir="${2:-/tmp/tdgr-slurm-smoke}"
export SLURM_CONF="${TDGR_SLURM_DIR:-/tmp/tdgr-slurm}/slurm.conf"
fail() { echo "slurm-smoke: FAIL: $*" >&2; exit 1; }
sinfo -h -o %T 2>/dev/null | grep -q idle || "$here/slurm-local.sh" start
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir"
"$tdgr" collect --out demos.tdgrd --per-task 2 --threads 1 >/dev/null 2>&1
cat > sweep.json <<JSON
{"preset": "smoke",
 "settings": {"data": "$dir/demos.tdgrd", "eval-episodes": 2, "epochs": 3},
 "axes": {"method": ["tdgr"], "seed": [1, 2, 3]}}
JSON

echo "== 1. locally"
"$tdgr" sweep sweep.json --out local --jobs 2 --threads 2

echo "== 2. through Slurm"
wait_for() {  # JOBID: until no task of the array is pending or running
  while [ -n "$(squeue -h -j "$1" 2>/dev/null)" ]; do sleep 1; done
}
submit() { "$tdgr" sweep sweep.json --out slurm --threads 1 --slurm --time 00:10:00 --submit | tee submit.out >&2
  awk '/Submitted batch job/ {print $4}' submit.out; }
job="$(submit)"
[ -n "$job" ] || fail "sbatch printed no job id"
echo "job array $job"
checkpoints() { (ls "slurm/runs/method-tdgr_seed-$1/checkpoints" 2>/dev/null || true) | wc -l; }
until_checkpoints() {  # SEED: until its run has finished two stages (it is then resumable, not finished)
  for _ in $(seq 600); do [ "$(checkpoints "$1")" -ge 2 ] && return; sleep 0.1; done
  fail "seed $1 never checkpointed"
}
# task 1 is cancelled, then task 2 (which starts in its place) requeued, as the job script does itself
# near its time limit
until_checkpoints 2
scancel "${job}_1"
echo "cancelled ${job}_1 after $(checkpoints 2) checkpoints"
until_checkpoints 3
scontrol requeue "${job}_2"
echo "requeued ${job}_2 after $(checkpoints 3) checkpoints"
wait_for "$job"
grep -q '"phase": *"resume"' slurm/runs/method-tdgr_seed-3/progress.jsonl || fail "the requeued task did not resume"
"$tdgr" sweep sweep.json --out slurm --status
grep -q '"complete": *true' slurm/runs/method-tdgr_seed-2/metrics.json 2>/dev/null && fail "the cancelled run completed"
echo "== resubmitting what is unfinished"
job2="$(submit)"
grep -q '^#SBATCH --array=1$' slurm/sweep.sbatch || fail "the second array is not just task 1: $(grep array slurm/sweep.sbatch)"
wait_for "$job2"
"$tdgr" sweep sweep.json --out slurm --status | tee status.out
grep -q "^3 of 3 complete" status.out || fail "not all complete"
grep -q '"phase": *"resume"' slurm/runs/method-tdgr_seed-2/progress.jsonl || fail "the requeued run did not resume"
echo "== 3. the same report from both"
"$tdgr" report local/runs/* | tee report-local.md
"$tdgr" report slurm/runs/* > report-slurm.md
"$tdgr" report local/runs/* --format csv > local.csv
"$tdgr" report slurm/runs/* --format csv > slurm.csv
# everything but the wall times and peak memory (columns wall_s .. peak_rss_mib)
strip() { python3 -c "import csv,sys; [print([v for k,v in r.items() if k not in ('wall_s','replay_s','learner_s','generator_s','eval_s','peak_rss_mib')]) for r in csv.DictReader(open(sys.argv[1]))]" "$1"; }
[ "$(strip local.csv)" = "$(strip slurm.csv)" ] || fail "reports differ: $(diff <(strip local.csv) <(strip slurm.csv))"
for s in 1 2 3; do
  python3 - "$s" <<'PY' || fail "seed $s: success matrices differ"
import json, sys
s = sys.argv[1]
a = json.load(open(f"local/runs/method-tdgr_seed-{s}/metrics.json"))["success_matrix"]
b = json.load(open(f"slurm/runs/method-tdgr_seed-{s}/metrics.json"))["success_matrix"]
sys.exit(0 if a == b else 1)
PY
done
echo "slurm-smoke: OK: the local and Slurm sweeps agree, the cancelled task resumed on resubmission"
