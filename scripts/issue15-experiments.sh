#!/usr/bin/env bash
# Every run and table of the README's "Results on the current default" and the sections after it (issue 15), resumable: a
# finished run is skipped, a stopped one resumed (scripts/experiment.sh pins the binary each used).
# About 25-45 minutes a t-DGR run on 2 idle cores; run it in pieces with STEP=NAME.
set -euo pipefail
cd "$(dirname "$0")/.."
tdgr=build/release/trainer/tdgr
bench=build/release/bench/tdgr_bench_replay
[ -f runs/cw10.tdgrd ] || "$tdgr" collect --out runs/cw10.tdgrd --per-task 100 --seed 1
D="--data runs/cw10.tdgrd --preset default --benchmark cw10"
step="${STEP:-all}"
want() { [ "$step" = all ] || [ "$step" = "$1" ]; }

if want tdgr; then  # the default (cosine learner lr), 5 seeds
  for s in ${SEEDS:-1 2 3 4 5}; do scripts/experiment.sh runs/tdgrcos-s$s --method tdgr --seed "$s" $D; done
fi
if want constant; then  # the default before the cosine: standardised windows, constant learner lr
  for s in ${SEEDS:-1 2}; do
    scripts/experiment.sh runs/tdgr-s$s --method tdgr --lr-schedule constant --seed "$s" $D
  done
  for s in ${SEEDS:-1 2 3}; do
    scripts/experiment.sh runs/multitask-s$s --method multitask --lr-schedule constant --seed "$s" $D
  done
fi
if want oracle; then  # the protocol's ceiling: stored real trajectories through the same budget
  # (runs/oracle-s1 was made with the constant lr: STEP=constant's setting)
  for s in ${SEEDS:-1 2 3}; do
    scripts/experiment.sh runs/oraclecos-s$s --method tdgr --replay oracle --seed "$s" $D
  done
fi
if want first-stage; then  # hammer, the first task, with more learner epochs at its stage (free in wall time)
  for s in ${SEEDS:-3 4}; do
    scripts/experiment.sh runs/tdgrcos-fse100-s$s --method tdgr --first-stage-epochs 100 --seed "$s" $D
  done
fi
if want oewc; then  # issue 16's regularisation baseline, and finetune beside it
  for s in ${SEEDS:-1 2 3}; do scripts/experiment.sh runs/oewc-s$s --method oewc --seed "$s" $D; done
  for s in ${SEEDS:-1 2}; do scripts/experiment.sh runs/finetune-s$s --method finetune --seed "$s" $D; done
fi
if want baselines; then  # table (a)'s generative-replay baselines, and finetune's third seed
  for s in ${SEEDS:-1 2 3}; do scripts/experiment.sh runs/dgr-s$s --method dgr --seed "$s" $D; done
  for s in ${SEEDS:-1 2 3}; do scripts/experiment.sh runs/cril-s$s --method cril --seed "$s" $D; done
  for s in ${SEEDS:-3}; do scripts/experiment.sh runs/finetune-s$s --method finetune --seed "$s" $D; done
fi
if want packnet; then  # issue 16's parameter-isolation baseline; CW20 and BB10 beside oEWC's (1 seed each)
  for s in ${SEEDS:-1 2 3}; do scripts/experiment.sh runs/packnet-s$s --method packnet --seed "$s" $D; done
  B="--data runs/cw10.tdgrd --preset default"
  for bench in cw20 bb10; do
    scripts/experiment.sh runs/packnet-$bench-s1 --method packnet --seed 1 $B --benchmark $bench
  done
  for bench in cw20 bb10; do
    scripts/experiment.sh runs/oewc-$bench-s1 --method oewc --seed 1 $B --benchmark $bench
  done
fi
if want packnet-whole; then  # PackNet evaluated as the reference does (every task on the whole network)
  for s in ${SEEDS:-1}; do
    scripts/experiment.sh runs/packnet-whole-s$s --method packnet --packnet-eval whole --seed "$s" $D
  done
fi
if want gan; then  # issue 16's GAN rows: t-DGR, DGR and CRIL with the WGAN-GP generator
  for m in ${METHODS:-dgr tdgr cril}; do
    for s in ${SEEDS:-1 2 3}; do
      scripts/experiment.sh runs/$m-gan-s$s --method $m --generator gan --seed "$s" $D
    done
  done
fi
if want multitask; then
  for s in ${SEEDS:-1 2 3}; do scripts/experiment.sh runs/mtcos-s$s --method multitask --seed "$s" $D; done
fi
if want ratio; then  # table (d): t-DGR and DGR at r = 0.5 .. 0.8 (r = 0.9 is the default: the runs above)
  for s in ${SEEDS:-1 2 3}; do
    for m in ${METHODS:-tdgr dgr}; do
      for r in ${RATIOS:-0.5 0.7 0.6 0.8}; do
        name=$m; [ "$m" = tdgr ] && name=tdgrcos
        scripts/experiment.sh runs/$name-r$r-s$s --method "$m" --replay-ratio "$r" --seed "$s" $D
      done
    done
  done
fi
if want cw20bb10; then  # tables (b) and (c): t-DGR and DGR on BB10 and CW20
  B="--data runs/cw10.tdgrd --preset default"
  for s in ${SEEDS:-1 2 3}; do
    for m in ${METHODS:-tdgr dgr}; do
      for bench in ${BENCHES:-bb10 cw20}; do
        name=$m; [ "$m" = tdgr ] && name=tdgrcos
        scripts/experiment.sh runs/$name-$bench-s$s --method "$m" --seed "$s" $B --benchmark $bench
      done
    done
  done
fi
if want report; then
  "$tdgr" report runs/tdgrcos-s[0-9]* runs/mtcos-s*
  "$tdgr" report runs/tdgrcos-s3 runs/tdgrcos-fse100-s3
  "$tdgr" report runs/oewc-s* runs/finetune-s*
  "$tdgr" report runs/tdgrcos-s[0-9]* runs/oraclecos-s*
  "$tdgr" report runs/dgr-s* runs/cril-s*
  "$tdgr" report runs/packnet-s* runs/packnet-whole-s* runs/oewc-s[0-9]*
  "$tdgr" report runs/dgr-s* runs/dgr-gan-s* runs/tdgrcos-s[0-9]* runs/tdgr-gan-s* runs/cril-s* runs/cril-gan-s*
  "$tdgr" report runs/packnet-cw20-s1 runs/oewc-cw20-s1 runs/packnet-bb10-s1 runs/oewc-bb10-s1
  "$tdgr" report runs/tdgr-s* runs/oracle-s* runs/multitask-s*
  "$tdgr" report runs/tdgrcos-r*-s* runs/dgr-r*-s* runs/tdgrcos-s[0-9]* runs/dgr-s[0-9]*
  "$tdgr" report runs/tdgrcos-bb10-s* runs/dgr-bb10-s*
  "$tdgr" report runs/tdgrcos-cw20-s* runs/dgr-cw20-s*
  "$tdgr" fidelity --run runs/tdgrcos-s1
fi
if want bench; then  # the collapse and its repair, from scratch on one task
  "$bench" --data runs/cw10.tdgrd --task push-wall --steps 4000,8000,12000 --window-norm none
  "$bench" --data runs/cw10.tdgrd --task push-wall --steps 4000,8000,12000 --window-norm task
  "$bench" --data runs/cw10.tdgrd --task push-wall --steps 4000,8000 --window-norm task --prediction v
  "$bench" --data runs/cw10.tdgrd --task push-wall --steps 4000,8000 --window-norm task --prediction epsilon \
    --unet small-skip
  for norm in none task; do
    "$bench" --data runs/cw10.tdgrd --task hammer,push-back,stick-pull,push --steps 8000 --window-norm "$norm"
  done
fi
