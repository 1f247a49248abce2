#!/usr/bin/env bash
# Installs the Debian 12 packages RiserLab needs, only those that are missing.
# Usage: scripts/install-deps.sh [core|all]   (core: engine + CLI + tests; all: also render/GUI)
set -euo pipefail

core=(build-essential cmake pkg-config procps
      zlib1g-dev liblapack-dev libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev libeigen3-dev
      libgtest-dev libgmock-dev libbenchmark-dev clang
      libvtk9-dev libosmesa6-dev libglew-dev ffmpeg
      qt6-base-dev libqt6opengl6-dev qt6-charts-dev libgl-dev xvfb xauth)

want=("${core[@]}")

missing=()
for pkg in "${want[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages and not root; run: sudo apt-get install ${missing[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
