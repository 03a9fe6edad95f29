#!/usr/bin/env bash
# The whole test suite: configure, build, run every CTest test (unit, GL differential, golden,
# hostile input), then the libFuzzer targets for a bounded time. The README's second command.
#   scripts/test.sh              RelWithDebInfo build in build/
#   scripts/test.sh --sanitize   the same suite built with clang -fsanitize=address,undefined in
#                                build-sanitize/ (slow: about 3x the normal run); no fuzzing
set -euo pipefail
cd "$(dirname "$0")/.."
sanitize=0
[ "${1:-}" = "--sanitize" ] && sanitize=1
jobs=${PS1X_JOBS:-$(nproc)}
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
if [ "$sanitize" = 1 ]; then
  build=${PS1X_BUILD_DIR:-build-sanitize}
  san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_C_FLAGS="$san" -DCMAKE_CXX_FLAGS="$san" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DPS1X_BENCH=OFF >/dev/null
  cmake --build "$build" -j "$jobs"
  # Leaks inside the system GL stack (Mesa/llvmpipe, LLVM) are not ps1x's: suppressed by library
  # name only (scripts/lsan.supp). Every report from ps1x code still fails the test.
  export ASAN_OPTIONS="fast_unwind_on_malloc=0:detect_leaks=1:abort_on_error=0:halt_on_error=1:detect_odr_violation=0"
  export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 1800
  exit 0
fi
build=${PS1X_BUILD_DIR:-build}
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
