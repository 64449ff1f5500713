#!/usr/bin/env bash
# Coverage-guided fuzzing of every parser (docs/reliability.md):
#   scripts/fuzz.sh [SECONDS_PER_TARGET]      (default 60)
# Builds the fuzz_<format> targets (clang, ASan + UBSan + libFuzzer; FENESTRA_FUZZ=ON) in their own
# build dir, replays fuzz/regression/<format>/ (inputs that once failed), then fuzzes each target for
# SECONDS_PER_TARGET from the seeds in fuzz/corpus/<format>/ plus what earlier runs found (kept in the
# build dir). Prints per target: executions, coverage (edges, libFuzzer's "cov"), features, findings.
# Exits non-zero on any finding (crash, sanitizer report, leak, timeout, out-of-memory); the failing
# input is left in BUILD/fuzz-artifacts/<format>/ — fix the bug, then copy it to fuzz/regression/.
# Environment: FENESTRA_FUZZ_BUILD_DIR (default build-fuzz/), FENESTRA_FUZZ_TARGETS (e.g. "ply las"),
# FENESTRA_JOBS, FENESTRA_FUZZ_NO_BUILD=1 (use the build dir as it is), FENESTRA_FUZZ_RUNS=N (instead
# of a time: N inputs per target from a fixed seed, so a CI run is the same run every time).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
build="${FENESTRA_FUZZ_BUILD_DIR:-$root/build-fuzz}"
jobs="${FENESTRA_JOBS:-$(nproc)}"
all_targets="ply las laz pcd xyz obj off citygml cityjson citymodel offc project script image"
targets="${FENESTRA_FUZZ_TARGETS:-$all_targets}"

if [[ "${FENESTRA_FUZZ_NO_BUILD:-0}" != 1 ]]; then
  # One instrumented build serves scripts/test.sh's sanitized ctest run and the fuzzers.
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O1 -gline-tables-only" "-DCMAKE_C_FLAGS_RELEASE=-O1 -gline-tables-only" \
    -DFENESTRA_FUZZ=ON -DFENESTRA_BUILD_BENCH=OFF >/dev/null
  build_targets=()
  for t in $targets; do
    [[ -f "$root/fuzz/fuzz_$t.cpp" ]] && build_targets+=("fuzz_$t")
  done
  cmake --build "$build" -j "$jobs" --target "${build_targets[@]}"
fi

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
log="$build/fuzz-logs"
mkdir -p "$log"
# One target: replay its regressions, then fuzz it. Writes its summary line to $log/$t.summary and
# returns non-zero on a finding. Targets run $jobs at a time (each libFuzzer process is one thread).
fuzz_one() {
  local t="$1"
  local bin="$build/fuzz/fuzz_$t"
  if [[ ! -x "$bin" ]]; then
    if [[ -f "$root/fuzz/fuzz_$t.cpp" ]]; then
      echo "fuzz: $bin was not built"
      printf '%-10s %10s %8s %8s  %s\n' "$t" - - - "NOT BUILT" >"$log/$t.summary"
      return 1
    fi
    : >"$log/$t.summary"
    return 0
  fi
  local artifacts="$build/fuzz-artifacts/$t/"
  local corpus="$build/fuzz-corpus/$t"
  mkdir -p "$artifacts" "$corpus"
  local status=ok
  # 1. Every input that once failed must now pass (each runs once).
  local regressions=("$root/fuzz/regression/$t"/*)
  if [[ -e "${regressions[0]}" ]]; then
    if ! "$bin" -timeout=20 -rss_limit_mb=2048 -malloc_limit_mb=1024 "${regressions[@]}" >"$log/$t.regression.log" 2>&1; then
      status="REGRESSION"
    fi
  fi
  # 2. Fuzz. -timeout: one input running 10 s is a hang; -malloc_limit_mb: a reader that believes
  # a header's count and allocates a GiB is a finding, not a slow test.
  local budget=(-max_total_time="$seconds")
  [[ -n "${FENESTRA_FUZZ_RUNS:-}" ]] && budget=(-runs="$FENESTRA_FUZZ_RUNS" -seed=1)
  if ! "$bin" "${budget[@]}" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1 \
      -artifact_prefix="$artifacts" "$corpus" "$root/fuzz/corpus/$t" >"$log/$t.log" 2>&1; then
    status="FINDING"
  fi
  local execs cov ft
  execs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log/$t.log" | grep -o '[0-9]*$' | tail -1 || true)"
  cov="$(grep -o 'cov: [0-9]*' "$log/$t.log" | tail -1 | grep -o '[0-9]*' || true)"
  ft="$(grep -o 'ft: [0-9]*' "$log/$t.log" | tail -1 | grep -o '[0-9]*' || true)"
  printf '%-10s %10s %8s %8s  %s\n' "$t" "${execs:-?}" "${cov:-?}" "${ft:-?}" "$status" >"$log/$t.summary"
  if [[ "$status" != ok ]]; then
    { echo "---- fuzz_$t: $status (log $log/$t.log, inputs in $artifacts)"
      grep -m1 -A25 -E 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|==ERROR|deadly signal|uncaught exception|terminate called' \
        "$log/$t.log" "$log/$t.regression.log" 2>/dev/null | head -40 || true; } >"$log/$t.report"
    return 1
  fi
}

failed=0
running=0
for t in $targets; do
  rm -f "$log/$t.summary" "$log/$t.report"
  fuzz_one "$t" &
  running=$((running + 1))
  if (( running >= jobs )); then
    wait -n || failed=1
    running=$((running - 1))
  fi
done
while (( running > 0 )); do
  wait -n || failed=1
  running=$((running - 1))
done
for t in $targets; do
  if [[ -f "$log/$t.report" ]]; then cat "$log/$t.report"; fi
done
printf '%-10s %10s %8s %8s  %s\n' target executions edges features result
for t in $targets; do cat "$log/$t.summary" 2>/dev/null || true; done
exit "$failed"
