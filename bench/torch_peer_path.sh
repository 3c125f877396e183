# Sourced by the *_vs_torch.sh benchmarks: sets $peer to shared/bench/torch_peer.sh ($TORCH_PEER, else
# found beside the checkout) and $ours to BUILD/bench/$1, or exits naming what is missing.
#   . "$here/torch_peer_path.sh" tdgr_bench_learner
peer=${TORCH_PEER:-}
if [ -z "$peer" ]; then
  for p in "$here/../../shared/bench/torch_peer.sh" /work/shared/bench/torch_peer.sh; do
    if [ -x "$p" ]; then peer=$p; break; fi
  done
fi
[ -n "$peer" ] || { echo "torch_peer.sh not found (set TORCH_PEER)" >&2; exit 1; }
ours="$build/bench/$1"
[ -x "$ours" ] || { echo "$ours not built (cmake --build $build --target $1)" >&2; exit 1; }
