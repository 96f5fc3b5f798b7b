#!/usr/bin/env bash
# Installs every Debian package HGPTrack needs. Idempotent: packages already
# present are skipped and nothing is printed for them.
# Usage: scripts/install-deps.sh [--test-data]
#   --test-data  also the packages that only tests read: opencv-doc, for the
#                street clip vtest.avi (assets/marks/README.md).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git ccache
  libeigen3-dev libtbb-dev liblbfgspp-dev
  libopencv-dev libavformat-dev libavcodec-dev libavutil-dev libswscale-dev
  libglfw3-dev libimgui-dev libosmesa6-dev libgl-dev
  libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
  xvfb xauth
)
if [[ "${1:-}" == "--test-data" ]]; then
  PACKAGES+=(opencv-doc)
elif [[ -n "${1:-}" ]]; then
  echo "install-deps: unknown option $1 (usage: scripts/install-deps.sh [--test-data])" >&2
  exit 2
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}" >&2
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
