#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs Fenestra on the bundled
# sample. With a display it opens the studio on the sample façade; without one it runs the batch
# pipeline and writes its outputs to out/ (or $FENESTRA_OUT), saying where.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${FENESTRA_BUILD_DIR:-$root/build}"
out="${FENESTRA_OUT:-$root/out}"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"

if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ] && [ -x "$build/src/app/fenestra" ] && [ "${FENESTRA_BATCH:-0}" != 1 ]; then
  echo "Opening the studio on assets/facade_sample.png (set FENESTRA_BATCH=1 for the batch pipeline)"
  exec "$build/src/app/fenestra" "$root/assets/facade_sample.png"
fi

cli="$build/src/cli/fenestra-cli"
mkdir -p "$out"
echo "No display: running the batch pipeline on the bundled samples"

# 1. Photo: model the procedural façade with the scripted session, export 2.5-D OBJ and labels.
cp "$root/assets/facade_sample.png" "$out/facade_sample.png"
rm -f "$out/facade_sample.fenestra"
"$cli" run "$out/facade_sample.fenestra" "$root/assets/sample_session.txt"
"$cli" export "$out/facade_sample.fenestra" --obj "$out/facade_sample.obj" --labels "$out/facade_sample_labels.png"

# 2. Laser scan: the bundled synthetic street-level scan and its coarse building, split into
#    floors and tiles; the walls become editable façades of a project (open it in the studio).
"$cli" info "$root/assets/scans/scan.ply"
"$cli" info "$root/assets/scans/coarse.obj"
"$cli" facade-split --scan "$root/assets/scans/scan.ply" --mesh "$root/assets/scans/coarse.obj" \
  --json "$out/facade_split.json" --project "$out/scan_facades.fenestra"

# 3. The same scan enhanced end to end (mapping, splitting, template fitting, boolean sculpting)
#    with the templates of the sample's two window types (assets/templates/sample_*.offc; the
#    paper's Table 1 templates there fit the paper's buildings, not this one); the detailed mesh is
#    written as OBJ.
"$cli" enhance --scan "$root/assets/scans/scan.ply" --mesh "$root/assets/scans/coarse.obj" \
  --templates "$root/assets/templates/sample_window.offc,$root/assets/templates/sample_shop.offc" \
  --out "$out/scan_detailed.obj" --json "$out/enhance.json"

echo
echo "Outputs are in $out:"
ls -1 "$out" | sed 's/^/  /'
echo "The detailed model sculpted from the scan: $out/scan_detailed.obj (report: $out/enhance.json)"
