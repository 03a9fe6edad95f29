#!/bin/sh
# `ps1x golden` exit codes on a copy of one case, so the fixtures are never written:
# check 0 pass / 1 fail / 2 input error; update 1 changed / 0 unchanged. Usage: cli_exit_codes.sh PS1X SRC
set -u
PS1X=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$TMP/golden" "$TMP/shaders"
cp "$SRC/fixtures/shaders/pow_m8.psh" "$TMP/shaders/"
cp -r "$SRC/fixtures/golden/pow_m8_nv2x" "$TMP/golden/pow"
R="--root $TMP/golden --engine reference"
. "$(dirname "$0")/expect.sh"
expect 0 "stored case passes" "$PS1X" golden check pow $R
# Break one instruction modifier (the second squaring's _x4 -> _x2).
sed 's/^mul_x4 r0, r0, r0           ; squaring 2 of 3/mul_x2 r0, r0, r0/' "$SRC/fixtures/shaders/pow_m8.psh" >"$TMP/shaders/pow_m8.psh"
expect 1 "broken modifier fails" "$PS1X" golden check pow $R
grep -q "first divergent stage: stage 3" "$TMP/out.txt" || { echo "FAILED: no divergent stage 3 named"; cat "$TMP/out.txt"; fail=1; }
expect 1 "update rewrites and reports the change" "$PS1X" golden update pow $R
grep -q "changed final.exr" "$TMP/out.txt" || { echo "FAILED: update did not list final.exr"; fail=1; }
expect 0 "a second update changes nothing" "$PS1X" golden update pow $R
expect 0 "check passes after the update" "$PS1X" golden check pow $R
expect 2 "missing case" "$PS1X" golden check nope $R
mkdir -p "$TMP/golden/corrupt" && echo '{"run": ' >"$TMP/golden/corrupt/case.json"
expect 2 "corrupt case.json" "$PS1X" golden check corrupt $R
mkdir -p "$TMP/golden/noref" && cp "$TMP/golden/pow/case.json" "$TMP/golden/noref/"
expect 2 "missing reference" "$PS1X" golden check noref $R
expect 2 "bad --engine" "$PS1X" golden check pow --root "$TMP/golden" --engine gl
exit $fail
