#!/usr/bin/env bash
# Opens every scene of models/ in MuJoCo's own viewer (mujoco-simulate, Debian's libmujoco-samples)
# and saves a screenshot of each, headless under Xvfb. Usage: scripts/view_scenes.sh [OUT_DIR]
# Interactive use needs only: mujoco-simulate models/push.xml
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:-build/scene-shots}"
mkdir -p "$out"
for p in libmujoco-samples xvfb x11-apps imagemagick; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="${missing:-} $p"
done
if [ -n "${missing:-}" ]; then
  echo "view_scenes: installing$missing"
  ${SUDO:-$( [ "$(id -u)" -ne 0 ] && echo sudo )} apt-get install -y -qq $missing >/dev/null
fi
display=:97
Xvfb "$display" -screen 0 1280x800x24 >/dev/null 2>&1 &
xvfb=$!
trap 'kill $xvfb 2>/dev/null || true' EXIT
sleep 2
for scene in models/*.xml; do
  name=$(basename "$scene" .xml)
  case "$name" in options|table|robot) continue ;; esac   # shared includes, not scenes
  DISPLAY=$display mujoco-simulate "$scene" >"$out/$name.log" 2>&1 &
  viewer=$!
  sleep 6
  if ! kill -0 "$viewer" 2>/dev/null; then echo "view_scenes: $scene: the viewer exited"; cat "$out/$name.log"; exit 1; fi
  DISPLAY=$display xwd -root -silent | convert xwd:- -crop 853x533+0+0 "$out/$name.png"
  kill "$viewer"; wait "$viewer" 2>/dev/null || true
  echo "view_scenes: $scene opened; screenshot $out/$name.png"
done
