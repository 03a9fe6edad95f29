#!/usr/bin/env bash
# The whole test suite: configure, build, run every CTest test (unit, GL differential, golden),
# then the parse+validate fuzzer for a bounded time. The README's second command.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${PS1X_BUILD_DIR:-build}
jobs=${PS1X_JOBS:-$(nproc)}
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$jobs"
# GL tests need no display: OSMesa/llvmpipe renders in memory.
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 600
if [ -x scripts/fuzz.sh ] && [ "${PS1X_FUZZ_SECONDS:-60}" != 0 ]; then
  bash scripts/fuzz.sh "${PS1X_FUZZ_SECONDS:-60}"
fi
if [ -x scripts/check-format.sh ]; then
  bash scripts/check-format.sh
fi
