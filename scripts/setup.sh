#!/usr/bin/env bash
# Installs the Debian (bookworm) packages atmolut builds with, only those that are missing.
set -euo pipefail
packages=(cmake ninja-build g++ pkg-config libglm-dev libopenexr-dev libopenimageio-dev
          libcli11-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev
          # atmolut::gl and the GLSL checks: a headless GL context (EGL, Mesa's llvmpipe) and glslang
          libepoxy-dev libegl-dev libegl-mesa0 libgl1-mesa-dri glslang-tools
          # atmolut-viewer's window, its controls and its objects, and an X server for its tests
          libglfw3-dev libimgui-dev libtinygltf-dev xvfb xauth
          # atmolut bench's chart (speed_vs_error.png)
          gnuplot-nox)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "atmolut setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
