#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, and runs every test (ctest).
# GUI tests start their own Xvfb, so no display is needed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/install-oracles.sh"
export FENESTRA_REQUIRE_ORACLES=1
"$root/scripts/build.sh"
cd "${FENESTRA_BUILD_DIR:-$root/build}"
ctest --output-on-failure -j "${FENESTRA_JOBS:-$(nproc)}" --timeout 900
