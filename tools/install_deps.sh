#!/usr/bin/env bash
# Installs what snakesim needs from Debian 12's packages, only what is missing.
set -euo pipefail
pkgs=(build-essential cmake pkg-config libeigen3-dev libfcl-dev libccd-dev libosmesa6-dev
      libassimp-dev libgtest-dev libpng-dev libdeflate-dev nlohmann-json3-dev libcli11-dev libbenchmark-dev
      ffmpeg gnuplot-nox libopenmpi-dev openmpi-bin libjs-three chromium
      pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib clang-format)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all packages present"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install_deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
