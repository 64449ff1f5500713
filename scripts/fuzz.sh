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
failed=0
summary=()
for t in $targets; do
  bin="$build/fuzz/fuzz_$t"
  if [[ ! -x "$bin" ]]; then
    [[ -f "$root/fuzz/fuzz_$t.cpp" ]] && { echo "fuzz: $bin was not built"; failed=1; }
    continue
  fi
  artifacts="$build/fuzz-artifacts/$t/"
  corpus="$build/fuzz-corpus/$t"
  mkdir -p "$artifacts" "$corpus"
  status=ok
  # 1. Every input that once failed must now pass (each runs once).
  regressions=("$root/fuzz/regression/$t"/*)
  if [[ -e "${regressions[0]}" ]]; then
    if ! "$bin" -timeout=20 -rss_limit_mb=2048 -malloc_limit_mb=1024 "${regressions[@]}" >"$log/$t.regression.log" 2>&1; then
      status="REGRESSION"
      failed=1
    fi
  fi
  # 2. Fuzz. -timeout: one input running 10 s is a hang; -malloc_limit_mb: a reader that believes
  # a header's count and allocates a GiB is a finding, not a slow test.
  budget=(-max_total_time="$seconds")
  [[ -n "${FENESTRA_FUZZ_RUNS:-}" ]] && budget=(-runs="$FENESTRA_FUZZ_RUNS" -seed=1)
  if "$bin" "${budget[@]}" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1 \
      -artifact_prefix="$artifacts" "$corpus" "$root/fuzz/corpus/$t" >"$log/$t.log" 2>&1; then
    :
  else
    status="FINDING"
    failed=1
  fi
  execs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log/$t.log" | grep -o '[0-9]*$' | tail -1 || true)"
  cov="$(grep -o 'cov: [0-9]*' "$log/$t.log" | tail -1 | grep -o '[0-9]*' || true)"
  ft="$(grep -o 'ft: [0-9]*' "$log/$t.log" | tail -1 | grep -o '[0-9]*' || true)"
  summary+=("$(printf '%-10s %10s %8s %8s  %s' "$t" "${execs:-?}" "${cov:-?}" "${ft:-?}" "$status")")
  if [[ "$status" != ok ]]; then
    echo "---- fuzz_$t: $status (log $log/$t.log, inputs in $artifacts)"
    grep -m1 -A25 -E 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|==ERROR|deadly signal|uncaught exception|terminate called' \
      "$log/$t.log" "$log/$t.regression.log" 2>/dev/null | head -40 || true
  fi
done
printf '%-10s %10s %8s %8s  %s\n' target executions edges features result
printf '%s\n' "${summary[@]}"
exit "$failed"
