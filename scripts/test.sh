#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, and runs every test (ctest).
# GUI tests start their own Xvfb, so no display is needed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/install-oracles.sh"
export FENESTRA_REQUIRE_ORACLES=1
# The city runner's Slurm test starts its own one-node cluster (scripts/slurm-cluster.sh): required here.
export FENESTRA_REQUIRE_SLURM=1
"$root/scripts/build.sh"
cd "${FENESTRA_BUILD_DIR:-$root/build}"
ctest --output-on-failure -j "${FENESTRA_JOBS:-$(nproc)}" --timeout 900
# Issue 15: the same suite under ASan + UBSan + LeakSanitizer in a second, clang build dir, then every
# fuzz target for a fixed number of inputs from a fixed seed, so a CI run is the same run every time
# (scripts/sanitize.sh, docs/reliability.md; on a clean clone: build 895 s, suite 300 s, fuzz 156 s).
# FENESTRA_SANITIZE_STAGE=0 skips it for a quick local run.
if [[ "${FENESTRA_SANITIZE_STAGE:-1}" == 1 ]]; then
  FENESTRA_FUZZ_RUNS="${FENESTRA_FUZZ_RUNS:-20000}" "$root/scripts/sanitize.sh" "${FENESTRA_FUZZ_SECONDS:-10}"
fi
