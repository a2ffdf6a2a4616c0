#!/usr/bin/env bash
# The GNU parallel example of docs/scaling.md, run as written: 4 shards of an 8-variant wedge
# in 2 parallel jobs sharing a disk cache must produce each variant exactly once.
set -euo pipefail
grotto="$1"
source_dir="$2"
if ! command -v parallel >/dev/null 2>&1; then
  echo "GNU parallel is not installed (scripts/install-deps.sh installs it)" >&2
  exit 1
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
cp -r "$source_dir/graphs" graphs
seq 0 3 | parallel -j2 --halt now,fail=1 \
  "$grotto" eval graphs/paper-default.json --wedge noise.seed=0..7 --shard {}/4 \
    --cache cache/ -o 'out/cave_{noise.seed}.glb' --metrics out/metrics_{}.csv >/dev/null
count=$(ls out/*.glb | wc -l)
rows=$(cat out/metrics_*.csv | grep -vc '^index')
if [ "$count" -ne 8 ] || [ "$rows" -ne 8 ]; then
  echo "expected 8 outputs and 8 metric rows, got $count and $rows" >&2
  exit 1
fi
for s in 0 1 2 3 4 5 6 7; do test -s "out/cave_$s.glb"; done
echo "GNU parallel: 8 variants from 4 shards"
