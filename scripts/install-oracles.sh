#!/usr/bin/env bash
# Installs the tests' independent oracles (tests/oracles/package.json) from the npm registry into
# tests/oracles/node_modules. Idempotent: does nothing when the installed set matches the manifest.
# Node.js and npm come from Debian when the machine has none.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dir="$root/tests/oracles"
if ! command -v npm >/dev/null 2>&1; then
  # A bare Debian 12 has no Node.js; machines that already have one (of any origin) keep theirs.
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "install-oracles: installing Debian's nodejs and npm"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends nodejs npm
fi
stamp="$dir/node_modules/.fenestra-manifest"
if [ -f "$stamp" ] && cmp -s "$stamp" "$dir/package.json"; then
  echo "install-oracles: up to date"
  exit 0
fi
echo "install-oracles: installing test oracles into $dir/node_modules"
(cd "$dir" && npm install --no-audit --no-fund --loglevel=error)
cp "$dir/package.json" "$stamp"
