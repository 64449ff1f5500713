#!/bin/sh
# Runs a GL test executable under a private Xvfb (software rasteriser: Mesa llvmpipe), so render
# and studio tests are reproducible and need no desktop. Usage: run_under_xvfb.sh EXE [ARGS…]
# The X server picks a free display itself (-displayfd), so several suites can run at once (ctest
# runs the GL suites in parallel shards, tests/CMakeLists.txt); xvfb-run -a can hand two callers
# that start together the same display.
if ! command -v Xvfb >/dev/null 2>&1; then
  echo "Xvfb not found (Debian package xvfb)" >&2
  exit 1
fi
tmp="$(mktemp -d "${TMPDIR:-/tmp}/fenestra-xvfb.XXXXXX")" || exit 1
Xvfb -displayfd 3 -screen 0 1280x1024x24 -nolisten tcp 3>"$tmp/display" >"$tmp/xvfb.log" 2>&1 &
xvfb=$!
i=0
while [ ! -s "$tmp/display" ]; do
  if ! kill -0 "$xvfb" 2>/dev/null || [ "$i" -ge 300 ]; then
    echo "Xvfb did not start within 30 s:" >&2
    cat "$tmp/xvfb.log" >&2
    kill "$xvfb" 2>/dev/null
    rm -rf "$tmp"
    exit 1
  fi
  sleep 0.1
  i=$((i + 1))
done
DISPLAY=":$(head -n 1 "$tmp/display")" LIBGL_ALWAYS_SOFTWARE=1 "$@"
rc=$?
kill "$xvfb" 2>/dev/null
wait "$xvfb" 2>/dev/null
rm -rf "$tmp"
exit "$rc"
