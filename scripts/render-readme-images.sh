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

# Navigation meshes (docs/navigation.md): the graph plus a Navigation node fed by the export's
# cave and every Spline, whose navmesh a Render node shows from outside.
for name in branching self-crossing; do
  nav_graph="$frames_dir/$name-navigation.json"
  python3 - "$root/graphs/$name.json" "$nav_graph" <<'PY'
import json, sys
g = json.load(open(sys.argv[1]))
cave = next(l["from"] for l in g["links"] if l["to"] == "export.mesh")
g["nodes"]["navigation"] = {"type": "Navigation", "params": {}}
g["nodes"]["render"] = {"type": "Render", "params": {"camera": "outside", "width": 640, "height": 360}}
g["links"] += [{"from": cave, "to": "navigation.cave"}, {"from": "navigation.navmesh", "to": "render.mesh"}]
g["links"] += [{"from": k + ".curve", "to": "navigation.curves"} for k, v in g["nodes"].items() if v["type"] == "Spline"]
json.dump(g, open(sys.argv[2], "w"), indent=1, sort_keys=True)
PY
  "$grotto" eval "$nav_graph" --node render -o "$out/$name-navmesh.png" --quiet > /dev/null
done
