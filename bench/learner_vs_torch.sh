#!/bin/bash
# The learner's training speed against the PyTorch peer on this machine, side by side: for 1 and 2
# threads, tdgr_bench_learner and the fair PyTorch peer (shared/bench/torch_peer.sh torch_mlp_peer.py:
# Debian's torch with OpenBLAS, allocator thresholds raised) run alternately, ROUNDS times each, and the
# best round of each side is reported (plus tdgr's adaptive 2-thread mode against torch's 2 threads).
# Both take the median of single steps. The machine is shared: the load is printed with the table, and
# only numbers from one run of this script compare.
# usage: bench/learner_vs_torch.sh BUILD_DIR [ROUNDS]   (the first run may install torch: needs root)
# Never run by CI.
set -eu
build=${1:?usage: $0 BUILD_DIR [ROUNDS]}
rounds=${2:-2}
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck source=bench/torch_peer_path.sh
. "$here/torch_peer_path.sh" tdgr_bench_learner

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
load() { echo "load average $(cut -d' ' -f1-3 /proc/loadavg), cpu pressure $(sed -n 's/^some avg10=\([0-9.]*\) avg60=\([0-9.]*\).*/\1% (10 s), \2% (60 s)/p' /proc/pressure/cpu 2>/dev/null)"; }

echo "before: $(load)" | tee "$out/load"
"$peer" torch_mlp_peer.py --threads 1 --steps 50 >/dev/null  # first use installs torch; warms the caches
for r in $(seq 1 "$rounds"); do
  for t in 1 2; do
    "$ours" --threads "$t" --seconds 3 --json >>"$out/tdgr.$t"
    "$peer" torch_mlp_peer.py --threads "$t" >>"$out/torch.$t"
  done
  "$ours" --threads 2 --adaptive --seconds 3 --json >>"$out/tdgr.2a"
done
echo "after:  $(load)" | tee -a "$out/load"

/usr/bin/python3 - "$out" "$rounds" <<'EOF'
import json, sys, os
d, rounds = sys.argv[1], sys.argv[2]
def rows(name):
    with open(os.path.join(d, name)) as f:
        return [json.loads(l) for l in f if l.strip().startswith("{")]
print(f"\nlearner 49-512x4-4, batch 32, Adam: best of {rounds} alternating rounds per side (steps/s: median step)")
hdr = ("threads", "tdgr steps/s", "torch steps/s", "ratio", "tdgr fwd b1 us", "torch fwd b1 us",
       "tdgr fwd b32 us", "torch fwd b32 us", "tdgr GFLOP/s", "of 1-thr peak")
print("  ".join(f"{h:>15}" for h in hdr))
for name, t in (("1", "1"), ("2", "2"), ("2 adaptive", "2a")):
    a = max(rows(f"tdgr.{t}"), key=lambda r: r["train_steps_per_s"])
    b = max(rows(f"torch.{t[0]}"), key=lambda r: r["train_steps_per_s"])
    a1 = min(r["forward_batch1_us"] for r in rows(f"tdgr.{t}"))
    b1 = min(r["fwd_b1_us"] for r in rows(f"torch.{t[0]}"))
    a32 = min(r["forward_batch32_us"] for r in rows(f"tdgr.{t}"))
    b32 = min(r["fwd_b32_us"] for r in rows(f"torch.{t[0]}"))
    vals = (name, f"{a['train_steps_per_s']:.1f}", f"{b['train_steps_per_s']:.1f}",
            f"{a['train_steps_per_s'] / b['train_steps_per_s']:.2f}x", f"{a1:.1f}", f"{b1:.1f}", f"{a32:.1f}",
            f"{b32:.1f}", f"{a['gflops']:.1f}", f"{100 * a['gflops'] / a['gemm_peak_gflops']:.0f}%")
    print("  ".join(f"{v:>15}" for v in vals))
print("(2 adaptive: each step on 1 or 2 threads, whichever was faster lately, against torch on 2 threads; tdgr's"
      " batch-1 forward is the runtime's single-thread mlp_forward; peak: Eigen (32x512)x(512x512), 1 thread)")
print("all rounds, steps/s:")
for name, t in (("1", "1"), ("2", "2"), ("2 adaptive", "2a")):
    print(f"  threads {name}: tdgr " + ", ".join(f"{r['train_steps_per_s']:.0f}" for r in rows(f"tdgr.{t}")) +
          "; torch " + ", ".join(f"{r['train_steps_per_s']:.0f}" for r in rows(f"torch.{t[0]}")))
EOF
cat "$out/load"
