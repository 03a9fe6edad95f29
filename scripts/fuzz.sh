#!/usr/bin/env bash
# Runs every libFuzzer target (ASan + UBSan) for a bounded time, the total split across them:
#   ps1x_fuzz_check        shaders: Parse + Validate + Plan + Print (seeds: tests/fuzz/corpus)
#   ps1x_fuzz_scene        scene JSON (seeds: fixtures/scenes)
#   ps1x_fuzz_profile      profile JSON (seeds: tests/fuzz/seeds/profile)
#   ps1x_fuzz_golden_case  golden case.json (seeds: fixtures/golden/*/case.json)
#   ps1x_fuzz_image        images through OpenImageIO (seeds: the golden references, with the
#                          extension-selecting first byte)
# Fails on any crash, leak, UB report or broken property; the crashing input is left in
# $BUILD/fuzz-artifacts/.
#   scripts/fuzz.sh [SECONDS]      total time, default 60 (the shader target gets a third)
#   PS1X_FUZZ_BUILD=dir            build directory (default: build-fuzz in the repository)
#   PS1X_FUZZ_RUNS=N               instead of a time, N executions per target (long local runs)
#   PS1X_FUZZ_TARGETS="scene image" only these targets
set -euo pipefail
seconds="${1:-60}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PS1X_FUZZ_BUILD:-$root/build-fuzz}"
jobs="${PS1X_FUZZ_JOBS:-2}"
targets="${PS1X_FUZZ_TARGETS:-check scene profile golden_case image}"
san="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"

mkdir -p "$build"
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found (apt-get install clang)" >&2; exit 2; }
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_FLAGS="$san" -DCMAKE_CXX_FLAGS="$san" \
  -DPS1X_FUZZ=ON -DPS1X_BENCH=OFF >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log" >&2; exit 2; }
ninja -C "$build" -j "$jobs" $(for t in $targets; do echo "ps1x_fuzz_$t"; done)

# Seeds are copied into a work corpus so that the checked-in ones only change on purpose.
seed() {  # seed TARGET: fills $build/fuzz-corpus/TARGET
  local dir="$build/fuzz-corpus/$1" f i=0
  mkdir -p "$dir"
  case $1 in
    check) cp -n "$root"/tests/fuzz/corpus/* "$dir"/ 2>/dev/null || true ;;
    scene) cp -n "$root"/fixtures/scenes/*.json "$dir"/ 2>/dev/null || true ;;
    profile) cp -n "$root"/tests/fuzz/seeds/profile/*.json "$dir"/ 2>/dev/null || true ;;
    golden_case)
      for f in "$root"/fixtures/golden/*/case.json; do cp -n "$f" "$dir/case$((i++)).json"; done ;;
    image)  # first byte: 0 .png, 1 .exr (fuzz_image.cpp)
      for f in "$root"/fixtures/golden/*/ref/final.png; do
        { printf '\000'; cat "$f"; } >"$dir/png$((i++))"
      done
      for f in "$root"/fixtures/golden/*/ref/final.exr; do
        [ "$(wc -c <"$f")" -lt 65536 ] && { printf '\001'; cat "$f"; } >"$dir/exr$((i++))"
      done ;;
  esac
}

mkdir -p "$build/fuzz-artifacts"
n=$(echo $targets | wc -w)
for t in $targets; do
  seed "$t"
  # The shader target (the largest grammar) gets a third of the time, the others share the rest.
  if [ "$n" -gt 1 ]; then
    if [ "$t" = check ]; then share=$((seconds / 3)); else share=$(((seconds - seconds / 3) / (n - 1))); fi
  else
    share=$seconds
  fi
  limit=(-max_total_time="$share")
  [ -n "${PS1X_FUZZ_RUNS:-}" ] && limit=(-runs="$PS1X_FUZZ_RUNS")
  dict=()
  [ "$t" = check ] && dict=(-dict="$root/tests/fuzz/ps1x.dict")
  max_len=4096
  [ "$t" = image ] && max_len=65536
  echo "fuzz.sh: ps1x_fuzz_$t ${limit[*]}"
  # Leaks inside system libraries only (scripts/lsan.supp); full stacks so that they match.
  ASAN_OPTIONS="fast_unwind_on_malloc=0:${ASAN_OPTIONS:-}" \
  LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:${LSAN_OPTIONS:-}" \
  "$build/tests/fuzz/ps1x_fuzz_$t" "${limit[@]}" -max_len=$max_len -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 "${dict[@]}" \
    -artifact_prefix="$build/fuzz-artifacts/$t-" "$build/fuzz-corpus/$t"
done
echo "fuzz.sh: no crash in ${targets}"
