#!/usr/bin/env bash
# Regenerates the README pictures (docs/images/*.png) from the example graphs with
# `grotto render`: for every graph of the list that exists, an inside and an outside view and a
# fly-through contact sheet. Usage: scripts/render-readme-images.sh [path/to/grotto]
set -euo pipefail

root="$(cd "$(dirname "$0")/.." && pwd)"
grotto="${1:-$root/build/cli/grotto}"
out="$root/docs/images"
frames_dir="$(mktemp -d)"
trap 'rm -rf "$frames_dir"' EXIT

if [ ! -x "$grotto" ]; then
  echo "render-readme-images: $grotto not found; build first (scripts/build.sh) or pass its path" >&2
  exit 2
fi
mkdir -p "$out"

for name in paper-default self-crossing branching; do
  graph="$root/graphs/$name.json"
  [ -f "$graph" ] || { echo "render-readme-images: skipping $name (no graphs/$name.json)"; continue; }
  "$grotto" render "$graph" -o "$out/$name-inside.png" --camera inside --width 640 --height 360 --quiet
  "$grotto" render "$graph" -o "$out/$name-outside.png" --camera outside --width 640 --height 360 --quiet
  "$grotto" render "$graph" -o "$frames_dir/$name.png" --frames 8 --width 320 --height 180 \
    --contact-sheet "$out/$name-flythrough.png" --quiet
done

# Tunnel ends: the last metres of self-crossing looking at the end, open and sealed.
for ends in open sealed; do
  "$grotto" render "$root/graphs/self-crossing.json" --set "sweep.ends=$ends" --camera along:0.97 \
    -o "$out/self-crossing-end-$ends.png" --width 320 --height 180 --quiet
done
