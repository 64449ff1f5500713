#!/bin/sh
# Runs a GL test executable under a private Xvfb (software rasteriser: Mesa llvmpipe), so render
# and studio tests are reproducible and need no desktop. Usage: run_under_xvfb.sh EXE [ARGS…]
if ! command -v xvfb-run >/dev/null 2>&1; then
  echo "xvfb-run not found (Debian package xvfb)" >&2
  exit 1
fi
LIBGL_ALWAYS_SOFTWARE=1 exec xvfb-run -a -s "-screen 0 1280x1024x24" "$@"
