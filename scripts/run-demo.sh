#!/usr/bin/env bash
# run-demo.sh — the README's player command: installs dependencies, builds Release, opens faceplay on the
# default face in assets/ (any arguments are passed to faceplay; --demo-procedural for the procedural demo rig).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build/release -j "$(nproc)"
exec ./build/release/app/faceplay/faceplay "$@"
