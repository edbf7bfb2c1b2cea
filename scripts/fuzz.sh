#!/usr/bin/env bash
# fuzz.sh [seconds] [harness...] — runs FacePlay's libFuzzer harnesses (docs/fuzzing.md), one after the other, each
# for `seconds` (default 60) at nice 19: configures build/fuzz with clang (-DFPLAY_FUZZ=ON: ASan + UBSan + libFuzzer),
# writes the seed corpus, and fuzzes each harness over its working corpus build/fuzz/corpus/<harness> (seeds and the
# regression corpus tests/fuzz/<harness>/ are read, never written). Findings land in build/fuzz/artifacts/<harness>/;
# copy each into tests/fuzz/<harness>/ once fixed, so the normal test suite replays it. Prints executions, coverage
# and findings per harness; exits 1 when any harness found something.
# Needs clang and libclang-rt-14-dev (Debian 12: `apt-get install clang libclang-rt-14-dev`; not needed by the
# normal build or its tests).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-60}
shift || true
HARNESSES=("$@")
if ((${#HARNESSES[@]} == 0)); then HARNESSES=(gltf hss hss_structure obj livelink_csv pose script); fi
B=build/fuzz
cmake -S . -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -gline-tables-only" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DFPLAY_FUZZ=ON -DFPLAY_BUILD_TESTS=OFF -DFPLAY_BUILD_APP=OFF -DFPLAY_BUILD_BENCH=OFF -DFPLAY_WITH_CUDA=OFF \
  ${CMAKE_CXX_COMPILER_LAUNCHER:+-DCMAKE_CXX_COMPILER_LAUNCHER=$CMAKE_CXX_COMPILER_LAUNCHER} >/dev/null
targets=(fplay_fuzz_seeds)
for h in "${HARNESSES[@]}"; do targets+=("fplay_fuzz_$h"); done
nice -n 5 cmake --build "$B" -j "${JOBS:-2}" --target "${targets[@]}"
"$B/fuzz/fplay_fuzz_seeds" "$B/seeds"
found=0
printf '%-14s %8s %12s %8s %8s %s\n' harness seconds execs cov ft findings
for h in "${HARNESSES[@]}"; do
  seed=$h
  [[ $h == hss_structure ]] && seed=hss
  mkdir -p "$B/corpus/$h" "$B/artifacts/$h" "$B/logs"
  dirs=("$B/corpus/$h" "$B/seeds/$seed")
  [[ -d tests/fuzz/$h ]] && dirs+=("tests/fuzz/$h")
  log="$B/logs/$h.log"
  set +e
  ASAN_OPTIONS=abort_on_error=1:detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    nice -n 19 "$B/fuzz/fplay_fuzz_$h" -max_total_time="$SECONDS_EACH" -rss_limit_mb=4096 -timeout=20 -print_final_stats=1 \
    -artifact_prefix="$B/artifacts/$h/" "${dirs[@]}" >"$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' <<<"$last" | grep -o '[0-9]*' || true)
  ft=$(grep -o 'ft: [0-9]*' <<<"$last" | grep -o '[0-9]*' || true)
  n=$(find "$B/artifacts/$h" -type f | wc -l)
  printf '%-14s %8s %12s %8s %8s %s\n' "$h" "$SECONDS_EACH" "${execs:-?}" "${cov:-?}" "${ft:-?}" "$n (rc $rc, log $log)"
  if ((n > 0 || rc != 0)); then found=1; fi
done
exit $found
