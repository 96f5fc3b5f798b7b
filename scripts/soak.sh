#!/usr/bin/env bash
# Soak: the pipeline for 100 000 frames (synthetic points, the track-file
# sinks writing to build/soak/), its resident memory printed every 10 000
# frames. Exits 1 when memory grew by more than 16 MiB after warm-up.
# Usage: scripts/soak.sh [soak_pipeline options, see --help]
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target soak_pipeline
build/release/bench/soak_pipeline --out build/soak "$@"
