#!/usr/bin/env bash
# Grotto beside Blender 3.4 Geometry Nodes on issue 14's looping cave, N = 8 32 128 by default.
# Usage, from the repository root:
#   bench/compare-blender.sh [--grotto build/cli/grotto] [--blender blender] [--counts 8 32 128]
#                            [--with-512] [-r 3] [--nice 10] [--settle 5] [--out out/compare-blender]
# Prints Markdown tables on stdout (progress on stderr). docs/benchmarks.md, "Grotto beside
# Blender", says what is measured; bench/blender/compare.py does the work.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v python3 >/dev/null; then
  echo "compare-blender: error: python3 not found; install it (apt-get install -y python3)." >&2
  exit 2
fi
exec python3 bench/blender/compare.py "$@"
