#!/bin/sh
# `ps1x golden check --strict`: a change visible only in a stage register fails. On a copy of
# ps14_dependent_read whose references are made with c0 = 0.126: with c0 = 0.127 the mad of
# stage 2 moves r0 at every one of the 64x64 pixels, yet the phase-2 texld at r0 reads the same
# ramp values, so the final images match.
# Without --strict that is a warning (exit 0); with --strict a failure (exit 1).
# Usage: strict.sh PS1X SRC
set -u
PS1X=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
export TMPDIR="$TMP"
mkdir -p "$TMP/golden" "$TMP/shaders"
cp -r "$SRC/fixtures/golden/ps14_dependent_read" "$TMP/golden/case"
SHADER="$SRC/fixtures/shaders/ps14_dependent_read.psh"
set_c0() {
  sed "s/^def c0, 0.125, 0.125, 0.125, 0.125\$/def c0, $1, $1, $1, $1/" "$SHADER" >"$TMP/shaders/ps14_dependent_read.psh"
  grep -q "^def c0, $1, $1, $1, $1\$" "$TMP/shaders/ps14_dependent_read.psh" || { echo "FAILED: could not set c0 to $1"; exit 1; }
}
R="--root $TMP/golden --engine reference"
. "$(dirname "$0")/expect.sh"
set_c0 0.126
expect 1 "references made with c0 = 0.126" "$PS1X" golden update case $R
expect 0 "check --strict passes on the same shader" "$PS1X" golden check case $R --strict
set_c0 0.127
expect 0 "without --strict: a stage-only change is a warning" "$PS1X" golden check case $R
grep -q "^warn  case" "$TMP/out.txt" || { echo "FAILED: expected verdict warn"; cat "$TMP/out.txt"; fail=1; }
grep -q "first divergent stage: stage 2 .*4096 pixel(s) differ" "$TMP/out.txt" ||
  { echo "FAILED: expected stage 2 with all 64x64 = 4096 pixels differing"; cat "$TMP/out.txt"; fail=1; }
expect 1 "with --strict: the same change fails" "$PS1X" golden check case $R --strict
grep -q "^FAIL  case" "$TMP/out.txt" || { echo "FAILED: expected verdict FAIL"; cat "$TMP/out.txt"; fail=1; }
expect 1 "--strict --json" "$PS1X" golden check case $R --strict --json
grep -q '"verdict": "fail"' "$TMP/out.txt" || { echo "FAILED: expected \"verdict\": \"fail\" in --json"; cat "$TMP/out.txt"; fail=1; }
exit $fail
