#!/bin/sh
# `ps1x golden check --report DIR` over an existing folder needs --force, and --force clears the
# old report's cases; a run without --report leaves no ps1x-golden-* folder in the temporary
# directory (TMPDIR points at a private folder, so the count is this test's alone).
# Usage: report_and_temp.sh PS1X SRC
set -u
PS1X=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
mkdir -p "$TMP/golden" "$TMP/shaders" "$TMP/tmp"
export TMPDIR="$TMP/tmp"
cp "$SRC/fixtures/shaders/pow_m8.psh" "$TMP/shaders/"
cp -r "$SRC/fixtures/golden/pow_m8_nv2x" "$TMP/golden/pow"
R="--root $TMP/golden --engine reference"
. "$(dirname "$0")/expect.sh"
temp_folders() { find "$TMPDIR" -maxdepth 1 -name 'ps1x-golden-*' | wc -l; }

# An old report holding a case that no longer exists.
mkdir -p "$TMP/report/old_case"
echo old >"$TMP/report/index.html"
echo keep >"$TMP/report/notes.txt"
expect 2 "--report over an existing folder without --force" "$PS1X" golden check pow $R --report "$TMP/report"
grep -q "already exists" "$TMP/out.txt" || { echo "FAILED: no 'already exists' reason"; fail=1; }
[ -d "$TMP/report/old_case" ] && [ "$(cat "$TMP/report/index.html")" = old ] ||
  { echo "FAILED: the refused run touched the old report"; fail=1; }
expect 0 "--report --force replaces it" "$PS1X" golden check pow $R --report "$TMP/report" --force
[ ! -e "$TMP/report/old_case" ] || { echo "FAILED: the old case folder is still there"; fail=1; }
grep -q "pow" "$TMP/report/index.html" || { echo "FAILED: index.html was not rewritten"; fail=1; }
[ -d "$TMP/report/pow" ] || { echo "FAILED: no folder for case pow"; fail=1; }
[ -f "$TMP/report/notes.txt" ] || { echo "FAILED: a file that is not part of the report was removed"; fail=1; }
expect 2 "--report naming a file" "$PS1X" golden check pow $R --report "$TMP/report/notes.txt" --force

# A failing run without --report: no temporary folder before, none after.
before=$(temp_folders)
sed 's/^mul_x4 r0, r0, r0           ; squaring 2 of 3/mul_x2 r0, r0, r0/' "$SRC/fixtures/shaders/pow_m8.psh" >"$TMP/shaders/pow_m8.psh"
expect 1 "a failing case" "$PS1X" golden check pow $R
after=$(temp_folders)
[ "$before" -eq 0 ] && [ "$after" -eq 0 ] ||
  { echo "FAILED: ps1x-golden-* folders in TMPDIR: $before before, $after after (expected 0, 0)"; fail=1; }
exit $fail
