#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: install what is missing, build (Release), run the
# paper's scene (trajectory, events, summary, PNG frames and a video), and make the figures.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSNAKESIM_BUILD_TESTS=OFF
cmake --build build -j"$(nproc)"
build/snakesim run assets/scenes/paper.json --out out/paper --frames --video --camera follow
build/snakesim figures --out out/figures
echo "quickstart: outputs in out/paper (trajectory.csv, events.csv, summary.json, frames/, video.mp4) and out/figures"
