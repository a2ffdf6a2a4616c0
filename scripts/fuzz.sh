#!/usr/bin/env bash
# Builds grotto and the geometric fuzz harness into build/ (Release), then runs the harness.
# Every argument goes to grotto-fuzz (see docs/fuzz.md); the defaults below apply otherwise.
#   scripts/fuzz.sh                          # 1000 cases, seed 1, 2 jobs, failures in fuzz-failures/
#   scripts/fuzz.sh --cases 10000 --seed 7 --report fuzz-report.json
#   scripts/fuzz.sh --regressions tests/fuzz/regressions
set -euo pipefail
cd "$(dirname "$0")/.."
generator=()
command -v ninja >/dev/null 2>&1 && generator=(-G Ninja)
launcher=()
command -v ccache >/dev/null 2>&1 && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B build "${generator[@]}" "${launcher[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DGROTTO_BUILD_TESTS=ON >/dev/null
nice -n 10 cmake --build build --parallel "$(nproc)" --target grotto grotto-fuzz
args=("$@")
if [[ " ${args[*]-} " != *" --cases "* && " ${args[*]-} " != *" -n "* &&
      " ${args[*]-} " != *" --regressions "* ]]; then
  args+=(--cases 1000)
fi
if [[ " ${args[*]-} " != *" --failures "* ]]; then
  args+=(--failures fuzz-failures)
fi
exec build/tests/grotto-fuzz "${args[@]}"
