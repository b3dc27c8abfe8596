#!/usr/bin/env bash
# The main job on the built-in Earth default: bake the LUTs, render the sky and the planet,
# screenshot every view preset with atmolut-viewer, and write the speed-versus-error report.
# Output goes to out/ (override: ./scripts/demo.sh DIR).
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
"$tool" render --luts "$out/earth" --view sky --sun-zenith-deg 75 --out "$out/sky_sun75.png"
"$tool" render --luts "$out/earth" --view sky --sun-zenith-deg 89 --out "$out/sky_sun89.png"
"$tool" render --luts "$out/earth" --view space --sun-zenith-deg 60 --exposure 4 --out "$out/earth_from_space.png"
# atmolut-viewer, where atmolut::gl is built (epoxy and EGL found): a screenshot of every view
# preset (docs/views.md), rendered headless by the shared GLSL.
if grep -q '/atmolut_viewer.dir' build/release/CMakeFiles/TargetDirectories.txt; then
  cmake --build --preset release -j "$jobs" --target atmolut_viewer
  viewer=build/release/apps/viewer/atmolut-viewer
  for view in ground-noon sunset twilight flight-10km orbit-400km space; do
    case $view in twilight) exposure=1000 ;; space) exposure=4 ;; *) exposure=10 ;; esac
    "$viewer" --luts "$out/earth" --view "$view" --exposure "$exposure" --screenshot "$out/view_$view.png"
  done
  "$viewer" --view seed-scene --exposure 2 --screenshot "$out/view_seed-scene.png"
fi
"$tool" bench --preset earth --out "$out/report.md"
echo "atmolut demo: results in $out/ (report.md, *.png, earth/)"
