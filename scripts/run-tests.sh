#!/usr/bin/env bash
# run-tests.sh — the README's test command: installs dependencies (Debian 12 packages), builds Release with
# warnings as errors, runs the whole CTest suite, then builds core + its tests as a Debug build (no NDEBUG: the tests'
# floating-point traps and Eigen's assertions are on; -O1 keeps it quick) under ASan+UBSan and runs them with the
# fuzz corpus replays (label fuzz, docs/fuzzing.md). The sanitizer build leaves OpenBLAS out (its thread pool and
# allocator are not instrumented; the Release suite covers the OpenBLAS dense GEMV).
# Tests that need ../shared or a GPU report "Skipped" when those are absent. Build dirs: build/ci, build/asan.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
JOBS=${JOBS:-$(nproc)}
cmake -S . -B build/ci -G Ninja -DCMAKE_BUILD_TYPE=Release -DFPLAY_WERROR=ON
cmake --build build/ci -j "$JOBS"
ctest --test-dir build/ci -j "$JOBS" --output-on-failure --timeout 900
if [[ ${FPLAY_SKIP_ASAN:-0} != 1 ]]; then
  cmake -S . -B build/asan -G Ninja -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" -DFPLAY_SANITIZE=ON -DFPLAY_WERROR=ON \
    -DFPLAY_BUILD_APP=OFF -DFPLAY_WITH_CUDA=OFF -DFPLAY_BUILD_BENCH=OFF -DFPLAY_WITH_OPENBLAS=OFF
  cmake --build build/asan -j "$JOBS" --target fplay_tests_core fplay_fuzz_replays
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build/asan -L "core|fuzz" -j "$JOBS" --output-on-failure --timeout 900
fi
