#!/usr/bin/env bash
# The test command: set-up, the release build with every label but `long`, then the
# ASan + UBSan build running the `unit` label. Warnings are errors in both.
# ./scripts/test.sh long   runs the `long` label instead (tight Monte Carlo, big sweeps).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs"
if [ "${1:-}" = "long" ]; then
  ctest --preset long -j "$jobs"
  exit 0
fi
ctest --preset release -j "$jobs"
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize -j "$jobs"
ctest --preset sanitize -j "$jobs"
