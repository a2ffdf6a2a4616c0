#!/usr/bin/env bash
# Installs the Debian packages Grotto builds with, if any are missing. Idempotent; runs as root
# or through sudo. Nothing else is downloaded: the build uses only these packages.
set -euo pipefail

packages=(
  g++ cmake ninja-build pkg-config
  libcgal-dev libembree-dev libglm-dev libgmp-dev libmpfr-dev nlohmann-json3-dev libcli11-dev libtinygltf-dev libstb-dev libtbb-dev librecast-dev libmeshoptimizer-dev
  libgtest-dev libbenchmark-dev parallel
  libglfw3-dev libimgui-dev libgl-dev xvfb xauth libgl1-mesa-dri xdotool
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then
  sudo=()
elif command -v sudo >/dev/null 2>&1; then
  sudo=(sudo)
else
  echo "install-deps: missing ${missing[*]}; run as root or install sudo" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}"
"${sudo[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
