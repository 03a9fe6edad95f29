#!/usr/bin/env bash
# Runs the libFuzzer target ps1x_fuzz_check (Parse + Validate + Plan + Print, ASan + UBSan) for
# a bounded time from the seed corpus in tests/fuzz/corpus. Fails on any crash, leak, UB report or
# broken round trip; the crashing input is left in $BUILD/fuzz-artifacts/.
#   scripts/fuzz.sh [SECONDS]      default 60
#   PS1X_FUZZ_BUILD=dir            build directory (default: build-fuzz in the repository)
set -euo pipefail
seconds="${1:-60}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PS1X_FUZZ_BUILD:-$root/build-fuzz}"
jobs="${PS1X_FUZZ_JOBS:-2}"
san="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"

mkdir -p "$build"
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (apt-get install clang)" >&2; exit 2; }
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_FLAGS="$san" -DCMAKE_CXX_FLAGS="$san" \
  -DPS1X_FUZZ=ON -DPS1X_BENCH=OFF >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log" >&2; exit 2; }
ninja -C "$build" -j "$jobs" ps1x_fuzz_check

# Work on a copy so that the checked-in seed corpus only changes on purpose.
work="$build/fuzz-corpus"
mkdir -p "$work" "$build/fuzz-artifacts"
cp -n "$root"/tests/fuzz/corpus/* "$work"/ 2>/dev/null || true
"$build/tests/fuzz/ps1x_fuzz_check" -max_total_time="$seconds" -max_len=4096 -timeout=10 \
  -rss_limit_mb=2048 -print_final_stats=1 -dict="$root/tests/fuzz/ps1x.dict" \
  -artifact_prefix="$build/fuzz-artifacts/" "$work"
echo "fuzz.sh: no crash in ${seconds} s"
