#!/usr/bin/env bash
# The whole ctest suite under AddressSanitizer + UndefinedBehaviorSanitizer, then the fuzzers
# (issue 15, docs/reliability.md). One clang build in its own dir (FENESTRA_FUZZ=ON implies
# FENESTRA_SANITIZE=ON: every object carries ASan + UBSan + libFuzzer's coverage counters) serves
# both stages: -O1, no benchmarks. Any sanitizer report fails its test (UBSan is fatal, LeakSanitizer
# runs at exit). GUI suites run under their own Xvfb as in the normal build.
#   scripts/sanitize.sh [FUZZ_SECONDS_PER_TARGET]     (default 10; 0 skips the fuzz stage)
# Environment: FENESTRA_SANITIZE_BUILD_DIR (default build-sanitize/), FENESTRA_JOBS.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FENESTRA_SANITIZE_BUILD_DIR:-$root/build-sanitize}"
jobs="${FENESTRA_JOBS:-$(nproc)}"
fuzz_seconds="${1:-10}"

start=$(date +%s)
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -gline-tables-only" "-DCMAKE_C_FLAGS_RELEASE=-O1 -gline-tables-only" \
  -DFENESTRA_FUZZ=ON -DFENESTRA_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "$jobs"
built=$(date +%s)
echo "sanitize: build $((built - start)) s"

# LeakSanitizer: leaks inside system libraries we do not build (Mesa, X11, fontconfig) are listed in
# tests/sanitizer/lsan.supp; none of Fenestra's own code is. abort_on_error so a report is a failure
# even where a test harness would swallow the exit code.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=0}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/tests/sanitizer/lsan.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# The kill tests run a quarter of their kills here (tests/common/kill_harness.h): a sanitizer cannot
# report from a SIGKILLed process, and the Release suite has already run them in full.
(cd "$build" && FENESTRA_KILL_SHARE="${FENESTRA_KILL_SHARE:-0.25}" ctest --output-on-failure -j "$jobs" --timeout 1800)
tested=$(date +%s)
echo "sanitize: ctest under ASan+UBSan $((tested - built)) s"

if [[ "$fuzz_seconds" != 0 ]]; then
  FENESTRA_FUZZ_BUILD_DIR="$build" FENESTRA_FUZZ_NO_BUILD=1 "$root/scripts/fuzz.sh" "$fuzz_seconds"
  echo "sanitize: fuzzing $(( $(date +%s) - tested )) s"
fi
