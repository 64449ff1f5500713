#!/bin/sh
# Reproduces the auto-split table of docs/autosplit.md with the SHARED scorer
# (../shared/tools/score_splits_cmp.py) through the CLI: CMP 1-60 (the images the defaults were
# tuned on) and 61-120 (held out) scored separately, whole image, both axes.
#   bench/cmp_autosplit_eval.sh [CLI] [extra autosplit args, e.g. --mode paper --k 2]
# CLI defaults to build/src/cli/fenestra-cli. Prints the scorer's last line per half.
# (bench/bench_autosplit_cmp prints the same table in-process, all modes at once.)
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
cli=${1:-$here/build/src/cli/fenestra-cli}
[ $# -gt 0 ] && shift
extra="$*"
data=$here/../shared/data/cmp
scorer=$here/../shared/tools/score_splits_cmp.py
[ -f "$scorer" ] && [ -d "$data" ] || { echo "shared CMP data or scorer missing: nothing measured"; exit 0; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for half in 1-60 61-120; do
    lo=${half%-*}; hi=${half#*-}
    mkdir -p "$tmp/$half"
    i=$lo
    while [ "$i" -le "$hi" ]; do
        b=$(printf 'cmp_b%04d' "$i")
        for ext in jpg png xml; do ln -s "$data/$b.$ext" "$tmp/$half/$b.$ext"; done
        i=$((i + 1))
    done
    printf '%-7s %s: ' "$half" "${extra:-default}"
    python3 "$scorer" --data "$tmp/$half" \
        --cmd "$cli autosplit {image} --dir {dir} $extra --rect {x},{y},{w},{h} --json" | tail -1
done
