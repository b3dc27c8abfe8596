#!/usr/bin/env bash
# The main job on the built-in Earth default: bake the LUTs, render every view preset on the
# CPU (and with atmolut-viewer where GL is built), and write the speed-versus-error report with
# its plot. Output goes to out/ (override: ./scripts/demo.sh DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
out=${1:-out}
jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs" --target atmolut_tool
tool=build/release/apps/atmolut
mkdir -p "$out"
"$tool" bake --preset earth --out "$out/earth"
"$tool" info "$out/earth"
# Every view preset (docs/views.md) by the tables on the CPU, and the sky's fisheye.
for view in ground-noon sunset twilight flight-10km orbit-400km space; do
  "$tool" render --luts "$out/earth" --view "$view" --size 480x270 --out "$out/render_$view.png"
done
"$tool" render --preset seed --view seed-scene --size 480x270 --out "$out/render_seed-scene.png"
"$tool" render --luts "$out/earth" --view sky --sun-zenith-deg 75 --out "$out/sky_sun75.png"
# atmolut-viewer, where atmolut::gl is built (epoxy and EGL found): the same presets by the
# shared GLSL, headless, and its ms per frame by each method for the report.
viewer_args=()
if grep -q '/atmolut_viewer.dir' build/release/CMakeFiles/TargetDirectories.txt; then
  cmake --build --preset release -j "$jobs" --target atmolut_viewer
  viewer=build/release/apps/viewer/atmolut-viewer
  for view in ground-noon sunset twilight flight-10km orbit-400km space; do
    "$viewer" --luts "$out/earth" --view "$view" --exposure auto --screenshot "$out/view_$view.png"
  done
  "$viewer" --view seed-scene --exposure auto --screenshot "$out/view_seed-scene.png"
  "$viewer" --luts "$out/earth" --view ground-noon --size 640x360 --benchmark --frames 3 | tee "$out/viewer_benchmark.txt"
  viewer_args=(--viewer-benchmark "$out/viewer_benchmark.txt")
fi
# Speed against error of every method on one probe set (docs/bench.md): the table, the CSV and
# the plot in $out/bench. `bench --out DIR` without --quick is the full sweep (minutes).
"$tool" bench --quick --preset earth --out "$out/bench" "${viewer_args[@]}"
echo "atmolut demo: results in $out/ (bench/speed_vs_error.md and .png, render_*.png, view_*.png, earth/)"
