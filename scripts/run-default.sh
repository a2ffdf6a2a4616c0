#!/usr/bin/env bash
# Fresh machine to a cave: installs what is missing, builds, evaluates the default graph.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh -DGROTTO_BUILD_TESTS=OFF -DGROTTO_BUILD_BENCH=OFF
build/cli/grotto eval graphs/paper-default.json -o out/cave.glb
