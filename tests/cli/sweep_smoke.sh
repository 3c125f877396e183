#!/usr/bin/env bash
# Usage: sweep_smoke.sh TDGR TMPDIR. tdgr sweep end to end at the smoke preset (finetune, the cheapest
# method: the suite also runs it under the sanitizers), without a cluster: two runs locally with --jobs 2 (every run complete, a log each), the same sweep again trains nothing, a
# sweep stopped by SIGTERM passes it on and the same command then resumes its runs; --print-commands
# prints commands that run as they stand; --slurm writes a job array of only the unfinished points (a
# valid bash script) and none once all are complete; --continue refuses a folder of another
# configuration. (scripts/slurm-smoke.sh runs the array on a real Slurm.)
set -euo pipefail
tdgr="$1"; dir="$2/sweep-smoke"
rm -rf "$dir"; mkdir -p "$dir"; cd "$dir"
fail() { echo "sweep_smoke: $*"; exit 1; }
"$tdgr" collect --out demos.tdgrd --per-task 2 --threads 1 > /dev/null 2>&1
cat > sweep.json <<JSON
{"preset": "smoke", "settings": {"data": "demos.tdgrd", "eval-episodes": 1}, "axes": {"seed": [1, 2]}}
JSON
"$tdgr" sweep sweep.json --out out --axis method=finetune --jobs 2 --threads 2 > run.out 2> run.err \
  || fail "sweep failed: $(tail -5 run.err)"
for n in seed-1_method-finetune seed-2_method-finetune; do
  grep -q '"complete": *true' "out/runs/$n/metrics.json" || fail "$n did not complete"
  [ -s "out/logs/$n.log" ] || fail "no log for $n"
done
grep -q "^2 of 2 complete" run.out || fail "status: $(cat run.out)"
grep -q "2 runs, 0 complete, 2 to run (2 at a time, 1 thread each)" run.err || fail "$(head -1 run.err)"
before=$(cat out/runs/*/progress.jsonl | wc -l)
"$tdgr" sweep sweep.json --out out --axis method=finetune > again.out 2> again.err
grep -q "2 runs, 2 complete, 0 to run" again.err || fail "second call: $(head -1 again.err)"
[ "$(cat out/runs/*/progress.jsonl | wc -l)" -eq "$before" ] || fail "the second call trained again"

# a sweep whose settings changed does not take the old runs for its points
if "$tdgr" sweep sweep.json --out out --axis method=finetune --eval-episodes 2 > changed.out 2> changed.err; then
  fail "a changed sweep took the old runs"
fi
grep -q "seed-1_method-finetune: holds a run of another configuration (eval.episodes 1 vs 2); not run" changed.err \
  || fail "changed sweep: $(cat changed.err)"

# stopped by a signal: the runs stop with it, and the same command resumes them
"$tdgr" sweep sweep.json --out stop --axis method=finetune --jobs 2 --threads 2 > stop.out 2> stop.err &
sweep=$!
for _ in $(seq 300); do
  [ "$( (ls stop/runs/seed-1_method-finetune/checkpoints 2>/dev/null || true) | wc -l)" -ge 2 ] && break; sleep 0.05
done
kill -TERM $sweep
wait $sweep && fail "a stopped sweep exited 0"
grep -q "stopped by signal 15; the same command resumes the sweep" stop.err || fail "$(cat stop.err)"
[ -z "$(pgrep -f "train --continue --out $dir/stop" || true)" ] || fail "runs outlived their sweep"
"$tdgr" sweep sweep.json --out stop --axis method=finetune --jobs 2 --threads 2 > /dev/null 2> resume.err \
  || fail "resume: $(tail -3 resume.err)"
grep -q "seed-1_method-finetune: resumed" resume.err || fail "$(cat resume.err)"
grep -q '"phase": *"resume"' stop/runs/seed-1_method-finetune/progress.jsonl || fail "no resume in the progress log"
cmp -s <(python3 -c "import json;print(json.load(open('stop/runs/seed-1_method-finetune/metrics.json'))['success_matrix'])") \
       <(python3 -c "import json;print(json.load(open('out/runs/seed-1_method-finetune/metrics.json'))['success_matrix'])") \
  || fail "the resumed run's success matrix differs from the uninterrupted one's"

# --print-commands: one line a run, runnable as printed (a complete run reads itself back)
"$tdgr" sweep sweep.json --out out --axis method=finetune --print-commands > commands.txt
[ "$(wc -l < commands.txt)" -eq 2 ] || fail "expected 2 commands: $(cat commands.txt)"
grep -q -- "train --continue --out $dir/out/runs/seed-2_method-finetune --preset smoke --data $dir/demos.tdgrd" commands.txt \
  || fail "$(sed -n 2p commands.txt)"
bash -c "$(sed -n 1p commands.txt)" || fail "the printed command failed"
grep -q "complete; nothing to do" out/logs/seed-1_method-finetune.log || fail "the command did not read the run back"

# --slurm: only what is unfinished, then nothing
rm -rf out/runs/seed-2_method-finetune
"$tdgr" sweep sweep.json --out out --axis method=finetune --slurm --time 00:30:00 > slurm.out
grep -q "a job array of 1 run (of 2)" slurm.out || fail "$(cat slurm.out)"
grep -q '^#SBATCH --array=1$' out/sweep.sbatch || fail "array: $(grep array out/sweep.sbatch)"
grep -q '^#SBATCH --time=00:30:00$' out/sweep.sbatch || fail "no time limit"
grep -q '^#SBATCH --requeue$' out/sweep.sbatch || fail "not requeueable"
bash -n out/sweep.sbatch || fail "the job script is not valid bash"
SLURM_ARRAY_TASK_ID=1 SLURM_JOB_ID=1 SLURM_ARRAY_JOB_ID=1 bash out/sweep.sbatch || fail "the job script failed"
grep -q '"complete": *true' out/runs/seed-2_method-finetune/metrics.json || fail "the job script's run did not complete"
"$tdgr" sweep sweep.json --out out --axis method=finetune --slurm > slurm2.out
grep -q "all 2 runs are complete; nothing to submit" slurm2.out || fail "$(cat slurm2.out)"
[ ! -e out/sweep.sbatch ] || fail "a stale job script was left"

# --continue: a folder of another configuration is refused with one line
if "$tdgr" train --continue --out out/runs/seed-1_method-finetune --preset smoke --data demos.tdgrd --eval-episodes 1 \
     --method finetune --seed 7 > /dev/null 2> other.err; then fail "another configuration accepted"; fi
grep -q "holds a run of another configuration (seed 1 vs 7); use another --out" other.err || fail "$(cat other.err)"
[ "$(wc -l < other.err)" -eq 1 ] || fail "more than one line: $(cat other.err)"
# the report over the sweep's folders, with the runs' pictures and their memory curve
"$tdgr" report out/runs/* --memory-svg mem.svg --figures figs > report.md || fail "report failed"
grep -qE '^\| cw10 finetune \| 2 \| ' report.md || fail "report: $(cat report.md)"
grep -q "seed-1_method-finetune: stage 10 " mem.svg || fail "memory curve: no line for seed 1"
for f in success_matrix task_success; do
  grep -q "</svg>" "figs/seed-2_method-finetune.$f.svg" || fail "no $f picture"
done
echo "sweep_smoke: OK"
