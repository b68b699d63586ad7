#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine, builds twin and runs the main job on the default scene.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/twin run scenes/nipvss.yaml --out out/nipvss --force --video out/nipvss/rollout.mp4 --video-panel
