#!/usr/bin/env bash
# Fresh machine to a test report: installs what is missing, builds with -Werror, runs CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh -DGROTTO_WERROR=ON -DGROTTO_BUILD_TESTS=ON -DGROTTO_BUILD_BENCH=ON
cd build
ctest --output-on-failure --parallel "$(nproc)" --timeout 600
