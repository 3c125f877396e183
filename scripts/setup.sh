#!/usr/bin/env bash
# Installs the Debian packages tdgr needs, if any are missing (as root, or through sudo).
#   scripts/setup.sh           the host build
#   scripts/setup.sh --cross   also the aarch64 and 32-bit Arm cross compilers and qemu (toolchains/;
#                              scripts/test.sh)
#   scripts/setup.sh --armhf   the 32-bit Arm cross compiler and qemu alone
#   scripts/setup.sh --embedded the bare-metal Arm toolchain (arm-none-eabi, newlib) and qemu-system-arm
#                              (scripts/embedded-example.sh)
set -euo pipefail

packages=(build-essential cmake pkg-config libmujoco-dev libeigen3-dev libflatbuffers-dev flatbuffers-compiler
          libcli11-dev nlohmann-json3-dev doctest-dev libqhull-dev libgl-dev libopengl-dev)
for arg in "$@"; do
  case "$arg" in
    --cross) packages+=(g++-aarch64-linux-gnu g++-arm-linux-gnueabihf qemu-user) ;;
    --armhf) packages+=(g++-arm-linux-gnueabihf qemu-user) ;;
    --embedded) packages+=(gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
                           qemu-system-arm) ;;
    *) echo "setup: error: unknown option '$arg' (expected --cross, --armhf or --embedded)" >&2; exit 2 ;;
  esac
done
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
