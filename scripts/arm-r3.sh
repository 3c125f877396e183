#!/usr/bin/env bash
# issue 20's best scene set so far (arm-r3), as a scene variant: scripts/arm-r3.sh NAME [FILE 'SED' ...] adds more edits
set -euo pipefail
cd "$(dirname "$0")/.."
name="$1"; shift
# STICK_DRAG=none leaves stick_pull.xml as it is (arm-r2)
drag=(stick_pull.xml 's|<geom name="thermos_base" class="thermos" type="cylinder" pos="0 0 0.02"|<geom name="thermos_base" class="thermos" contype="1" friction="0.019 0.005 0.0001" type="cylinder" pos="0 0 0.0195"|')
[ "${STICK_DRAG:-}" != none ] || drag=()
exec scripts/scene-variant.sh "$name" \
  robot.xml 's/ priority="1"//g; s/solimp="0.95 0.99 0.001"/solimp="0.95 0.99 0.01"/g; s|<mujocoinclude>|<mujocoinclude>\n  <custom><numeric name="hand_tracking" data="0 0 0 0 0 0 2000 6000 0 0.7 33 0 -8.7 0.32"/></custom>|' \
  hammer.xml 's/ margin="0.003"/ margin="0.0005"/' \
  "${drag[@]}" "$@"
