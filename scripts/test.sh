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
# Issue 15: the same suite under ASan + UBSan in a second, clang build dir, then every fuzz target
# (scripts/sanitize.sh, docs/reliability.md). Opt-in until a full sanitized run is green on CI's
# machine: FENESTRA_SANITIZE_STAGE=1 (FENESTRA_FUZZ_SECONDS per target, default 10).
if [[ "${FENESTRA_SANITIZE_STAGE:-0}" == 1 ]]; then
  "$root/scripts/sanitize.sh" "${FENESTRA_FUZZ_SECONDS:-10}"
fi
