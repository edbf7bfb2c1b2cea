#!/usr/bin/env bash
# run-demo.sh — the README's player command: installs dependencies, builds Release, opens faceplay on the
# embedded procedural demo rig (any arguments are passed to faceplay).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build/release -j "$(nproc)"
exec ./build/release/app/faceplay/faceplay "$@"
