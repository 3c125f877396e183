#!/usr/bin/env bash
# Usage: ablate_smoke.sh TDGR TMPDIR. tdgr ablate (a sweep underneath) end to end at the smoke preset: the replay-ratio study
# writes its table (the shared settings, one row a ratio, a number in every cell), a second call reuses
# the finished runs and writes the same table, and the sampler study's table has its replay time and
# names a --first-stage-epochs override. Then tdgr report on those runs: one row for each configuration,
# runs that differ only outside the label (--first-stage-epochs) apart and named by what differs, and a
# run given twice refused.
set -euo pipefail
tdgr="$1"; dir="$2/ablate-smoke"
rm -rf "$dir"; mkdir -p "$dir"
fail() { echo "ablate_smoke: $*"; exit 1; }
"$tdgr" collect --out "$dir/demos.tdgrd" --per-task 2 --threads 1 > /dev/null
common=(--preset smoke --data "$dir/demos.tdgrd" --eval-episodes 1 --threads 1 --quiet)
"$tdgr" ablate replay-ratio --out "$dir/ratio" --ratios 0.5 0.9 --methods tdgr "${common[@]}" > "$dir/ratio.out" 2> "$dir/ratio.err"
table="$dir/ratio/replay-ratio.md"
[ -f "$table" ] || fail "no $table"
cmp -s "$table" "$dir/ratio.out" || fail "printed table differs from $table"
grep -q "^learner 1 epochs a stage, generator 20 steps a stage (+20 at the first), 1 evaluation episodes a task$" "$table" \
  || fail "shared settings missing from the header: $(sed -n 2p "$table")"
[ "$(grep -cE '^\| 0\.(50|90) \| [0-9]+\.[0-9] \|$' "$table")" -eq 2 ] || fail "expected rows for r = 0.50 and 0.90:
$(cat "$table")"
for r in 0.5 0.9; do
  grep -q '"complete": *true' "$dir/ratio/runs/replay-ratio-${r}_method-tdgr/metrics.json" || fail "r $r did not complete"
done
grep -q "<svg" "$dir/ratio/replay-ratio.svg" || fail "no replay-ratio.svg"
# Again: the finished runs are read back, not trained anew (no run's progress log grows).
before=$(cat "$dir"/ratio/runs/*/progress.jsonl | wc -l)
"$tdgr" ablate replay-ratio --out "$dir/ratio" --ratios 0.5 0.9 --methods tdgr "${common[@]}" > "$dir/ratio2.out" 2>/dev/null
cmp -s "$dir/ratio.out" "$dir/ratio2.out" || fail "the second call's table differs"
[ "$(cat "$dir"/ratio/runs/*/progress.jsonl | wc -l)" -eq "$before" ] || fail "the second call trained again"
"$tdgr" ablate sampler --out "$dir/sampler" --samplers ddim:2 ddim:4 --first-stage-epochs 2 "${common[@]}" > "$dir/sampler.out" 2>/dev/null
grep -q "^learner 1 epochs a stage (2 at the first), .*, replay ratio 0.90$" "$dir/sampler/sampler.md" \
  || fail "sampler header: $(sed -n 2p "$dir/sampler/sampler.md")"
grep -qE '^\| ddim:2 \| 2 \| [0-9]+\.[0-9] \| -?[0-9]+\.[0-9] \| [0-9]+ \| [0-9]+ \|$' "$dir/sampler/sampler.md" \
  || fail "sampler table: $(cat "$dir/sampler/sampler.md")"
r50="$dir/ratio/runs/replay-ratio-0.5_method-tdgr" r90="$dir/ratio/runs/replay-ratio-0.9_method-tdgr"
"$tdgr" report "$r50" "$r90" "$dir/sampler/runs/method-tdgr_sampler-ddim-4" > "$dir/report.out"
grep -qE '^\| cw10 tdgr \(r 0\.50, DDIM 4\) \| 1 \| [0-9]+\.[0-9] \|' "$dir/report.out" \
  || fail "report: no plain row for r = 0.50: $(cat "$dir/report.out")"
for n in 1 2; do
  grep -qE "^\| cw10 tdgr \(r 0\.90, DDIM 4\) \[first_stage_epochs $n\] \| 1 \| " "$dir/report.out" \
    || fail "report: no row for r = 0.90 with $n first-stage epochs: $(cat "$dir/report.out")"
done
# the same rows as CSV (one line each, the paper's t-DGR numbers at the same ratio beside ours: its
# table (d) for r = 0.5, table (a) for 0.9) and as LaTeX
"$tdgr" report "$r50" "$r90" --format csv > "$dir/report.csv"
head -1 "$dir/report.csv" | grep -q "^row,seeds,success,success_half,paper_success," || fail "csv header: $(head -1 "$dir/report.csv")"
grep -qE '^"cw10 tdgr \(r 0\.50, DDIM 4\)",1,[0-9.]+,,63\.200000,2\.600000,' "$dir/report.csv" \
  || fail "csv row: $(cat "$dir/report.csv")"
grep -qE '^"cw10 tdgr \(r 0\.90, DDIM 4\)",1,[0-9.]+,,81\.900000,3\.300000,' "$dir/report.csv" \
  || fail "csv row at r = 0.9: $(cat "$dir/report.csv")"
[ "$(wc -l < "$dir/report.csv")" -eq 3 ] || fail "csv: expected a header and two rows: $(cat "$dir/report.csv")"
"$tdgr" report "$r50" --format latex > "$dir/report.tex"
grep -q '^cw10 tdgr (r 0.50, DDIM 4) & 1 & [0-9.]* & 63.2 $\\pm$ 2.6 &' "$dir/report.tex" || fail "latex: $(cat "$dir/report.tex")"
if "$tdgr" report "$r50" --format html > /dev/null 2> "$dir/format.err"; then fail "--format html accepted"; fi
grep -q "unknown format 'html'" "$dir/format.err" || fail "format error: $(cat "$dir/format.err")"
if "$tdgr" report "$r90" "$r90/" > /dev/null 2> "$dir/report.err"; then
  fail "report counted one run twice"
fi
grep -q "the same configuration and seed (1) as" "$dir/report.err" || fail "report's error: $(cat "$dir/report.err")"
echo "ok: $(tr '\n' ' ' < "$table")"
