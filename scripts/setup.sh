#!/usr/bin/env bash
# Installs the Debian packages tdgr needs, if any are missing (as root, or through sudo).
set -euo pipefail

packages=(build-essential cmake pkg-config libmujoco-dev libeigen3-dev libflatbuffers-dev flatbuffers-compiler
          libcli11-dev doctest-dev libqhull-dev libgl-dev libopengl-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "setup: error: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
