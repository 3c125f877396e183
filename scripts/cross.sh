#!/usr/bin/env bash
# Cross builds of the runtime (toolchains/, README "Cross builds and the heap-free core").
#   scripts/cross.sh [PRESET...]            configure, build and test each cross preset (default: aarch64),
#                                           timing each phase; presets: aarch64, armhf, aarch64-runtime,
#                                           aarch64-dotprod (the int8 kernel on the Armv8.2 dot product)
#   scripts/cross.sh compare MODEL [CASES]  a policy's actions on this host and on aarch64 and armhf under
#                                           qemu, on the same seeded inputs: the largest difference (passes
#                                           at <= 1e-6); every side uses the build's default,
#                                           the fixed-order kernel (bit-identical); PORTABLE_MLP=OFF: Eigen's
# Installs the cross compilers and qemu first (scripts/setup.sh --cross). Uses -j$(nproc) unless JOBS is set.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${JOBS:-$(nproc)}"
case " $* " in
  *" armhf "* | " compare "*) bash scripts/setup.sh --cross --armhf ;;
  *) bash scripts/setup.sh --cross ;;
esac

timed() {  # timed LABEL COMMAND...: runs the command, then prints its wall time
  local label="$1" t0 t1
  shift
  t0=$(date +%s%N)
  "$@"
  t1=$(date +%s%N)
  local ms=$(((t1 - t0) / 1000000))
  printf '== %s: %d.%01d s\n' "$label" $((ms / 1000)) $((ms % 1000 / 100)) >&2
}

if [ "${1:-}" = "compare" ]; then
  model="${2:?usage: scripts/cross.sh compare MODEL [CASES]}"
  cases="${3:-1000}"
  portable="${PORTABLE_MLP:-ON}"  # ON (the default build): the fixed-order kernel on every side; OFF: Eigen's
  dir="build/compare/mlp-portable-$portable"
  out=$(mktemp -d)
  trap 'rm -rf "$out"' EXIT
  # The runtime core alone; the host with the release build's flags (-march=native).
  configure() {  # configure NAME [CMAKE ARGS...]
    local name="$1"
    shift
    cmake -S . -B "$dir/$name" -DCMAKE_BUILD_TYPE=Release -DTDGR_CORE_ONLY=ON -DTDGR_BUILD_TESTS=OFF \
      -DTDGR_PORTABLE_MLP="$portable" "$@" >/dev/null
    cmake --build "$dir/$name" -j "$jobs" --target tdgr-policy-eval >/dev/null
  }
  configure host
  "$dir/host/runtime/tdgr-policy-eval" "$model" "$cases" >"$out/host.txt"
  echo "TDGR_PORTABLE_MLP=$portable; host:    $(head -n 1 "$out/host.txt")"
  status=0
  for target in aarch64:qemu-aarch64:aarch64-linux-gnu armhf:qemu-arm:arm-linux-gnueabihf; do
    IFS=: read -r name qemu triple <<<"$target"
    command -v "$triple-g++" >/dev/null || continue
    configure "$name" --toolchain "toolchains/$triple.cmake"
    "$qemu" -L "/usr/$triple" "$dir/$name/runtime/tdgr-policy-eval" "$model" "$cases" >"$out/$name.txt"
    echo "$name: $(head -n 1 "$out/$name.txt")"
    # Line by line: the same task, and the largest |difference| of any action component.
    paste -d ' ' <(tail -n +2 "$out/host.txt") <(tail -n +2 "$out/$name.txt") | awk -v name="$name" '
      { n = NF / 2; if ($1 != $(n + 1)) bad = 1
        for (i = 2; i <= n; ++i) { d = $i - $(n + i); if (d < 0) d = -d; if (d > max) max = d
                                   if ($i == $(n + i)) same++; total++ } }
      END { printf "  %d cases, %d actions: max |host - %s| = %.3g, %d identical: %s\n", NR, total, name, max,
                   same, (bad || max > 1e-6) ? "FAIL (above 1e-6)" : "ok (within 1e-6)"
            exit (bad || max > 1e-6) }' || status=1
  done
  exit $status
fi

presets=("$@")
[ ${#presets[@]} -eq 0 ] && presets=(aarch64)
for preset in "${presets[@]}"; do
  timed "$preset configure" cmake --preset "$preset" >/dev/null
  timed "$preset build" cmake --build --preset "$preset" -j "$jobs" >/dev/null
  timed "$preset test" ctest --preset "$preset"
done
