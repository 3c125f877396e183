#!/bin/bash
# The U-net generator's speed against the PyTorch peer on this machine, side by side (issue 21): for
# the default preset's `small` layout (and, with CONFIGS, quarter and paper), tdgr_bench_unet and the
# peer (shared/bench/torch_peer.sh torch_unet_peer.py, Debian's torch with OpenBLAS, allocator
# thresholds raised) on 1 and 2 threads, run alternately ROUNDS times; the best round of each side.
# Training: batch 32 windows, L1 loss, Adam; one denoising evaluation: 64 windows (both sides). tdgr's
# U-net trains on one thread whatever it is given, so its 1-thread figure stands against both of the
# peer's. The machine is shared: the load is printed with the table, and only numbers from one run of
# this script compare.
# usage: bench/unet_vs_torch.sh BUILD_DIR [ROUNDS]   (the first run may install torch: needs root)
# Never run by CI.
set -eu
build=${1:?usage: $0 BUILD_DIR [ROUNDS]}
rounds=${2:-2}
configs=${CONFIGS:-small}
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=bench/torch_peer_path.sh
. "$here/torch_peer_path.sh" tdgr_bench_unet
load() { echo "load average $(cut -d' ' -f1-3 /proc/loadavg)"; }
peer_flags() {  # the peer's flags for a tdgr layout
  case "$1" in
    small) echo "--dim 32 --mults 1,2,4" ;;
    quarter) echo "--dim 32 --mults 1,2,4,8 --attention" ;;
    paper) echo "--dim 128 --mults 1,2,4,8 --attention" ;;
    *) echo "unknown layout $1" >&2; exit 1 ;;
  esac
}
field() { python3 -c "import json,sys; d=json.loads(sys.stdin.read()); print(d$1)"; }

echo "before: $(load)"
"$peer" torch_unet_peer.py --dim 8 --mults 1,2 --steps 3 >/dev/null  # first use installs torch
printf "%-8s %-12s %14s %14s %14s %14s %9s %9s\n" layout side "train steps/s" "(best of)" "denoise win/s" "(best of)" \
  "train x" "denoise x"
for c in ${configs//,/ }; do
  best_ours_t=0; best_ours_d=0
  declare -A best_t=([1]=0 [2]=0) best_d=([1]=0 [2]=0)
  for r in $(seq 1 "$rounds"); do
    j=$("$ours" --configs "$c" --no-sampling --json)
    t=$(field '["configs"][0]["train_steps_per_s"]' <<<"$j"); d=$(field '["configs"][0]["denoise_windows_per_s"]' <<<"$j")
    best_ours_t=$(python3 -c "print(max($best_ours_t, $t))"); best_ours_d=$(python3 -c "print(max($best_ours_d, $d))")
    for th in 1 2; do
      # shellcheck disable=SC2046
      pj=$("$peer" torch_unet_peer.py $(peer_flags "$c") --threads "$th" --sample-batch 64 --steps 50)
      pt=$(field '["train_steps_per_s"]' <<<"$pj"); pd=$(field '["denoise_windows_per_s"]' <<<"$pj")
      best_t[$th]=$(python3 -c "print(max(${best_t[$th]}, $pt))"); best_d[$th]=$(python3 -c "print(max(${best_d[$th]}, $pd))")
    done
  done
  printf "%-8s %-12s %14.1f %14s %14.0f %14s\n" "$c" "tdgr" "$best_ours_t" "$rounds" "$best_ours_d" "$rounds"
  for th in 1 2; do
    printf "%-8s %-12s %14.1f %14s %14.0f %14s %8.2fx %8.2fx\n" "$c" "torch, $th thr" "${best_t[$th]}" "$rounds" \
      "${best_d[$th]}" "$rounds" "$(python3 -c "print($best_ours_t / ${best_t[$th]})")" \
      "$(python3 -c "print($best_ours_d / ${best_d[$th]})")"
  done
done
echo "after: $(load)"
echo "(x: tdgr's figure over the peer's; tdgr_bench_unet's own peer columns are figures of an earlier run)"
