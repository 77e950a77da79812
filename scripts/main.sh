#!/usr/bin/env bash
# The main job: build the release tree and run SLAM on the built-in synthetic
# sequence (no download needed), printing the trajectory's ATE.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
if [ -x build/release/slam/slam-run ]; then
    exec build/release/slam/slam-run "$@"
fi
exec build/release/kpn/kpn-demo "$@"
