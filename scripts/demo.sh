#!/usr/bin/env bash
# The main job on the built-in Earth default: bake the LUTs, render the sky and the planet,
# and write the speed-versus-error report. Output goes to out/ (override: ./scripts/demo.sh DIR).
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
"$tool" bench --preset earth --out "$out/report.md"
echo "atmolut demo: results in $out/ (report.md, *.png, earth/)"
