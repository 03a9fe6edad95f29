#!/bin/sh
# `ps1x golden update` makes references on the reference engine unless --engine says otherwise,
# refuses a change from the engine provenance.json records without --change-engine, and records
# the command as typed, the git commit (null outside a repository) and the SHA-1 of every input
# (checked against sha1sum); `golden check` names a stale input before comparing.
# Usage: provenance.sh PS1X SRC
set -u
PS1X=$1
SRC=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
ROOT="$TMP/my golden"  # a space, so the recorded command must quote it
mkdir -p "$ROOT" "$TMP/shaders"
cp "$SRC/fixtures/shaders/pow_m8.psh" "$TMP/shaders/"
cp -r "$SRC/fixtures/golden/pow_m8_nv2x" "$ROOT/pow"
# A file texture instead of the generated ramp (any 8-bit image: the references are re-made).
cp "$SRC/fixtures/golden/pow_m8_nv2x/ref/final.png" "$ROOT/pow/tex.png"
sed 's/"0=ramp"/"0=tex.png"/' "$SRC/fixtures/golden/pow_m8_nv2x/case.json" >"$ROOT/pow/case.json"
PROV="$ROOT/pow/ref/provenance.json"
. "$(dirname "$0")/expect.sh"
has() {  # has FILE TEXT DESCRIPTION
  grep -qF -- "$2" "$1" || { echo "FAILED: $3: expected $2 in $1"; cat "$1"; fail=1; }
}

# 1. The default engine is the reference engine, whatever the case runs on (multipass).
expect 1 "update without --engine" "$PS1X" golden update pow --root "$ROOT"
has "$PROV" '"engine": "reference"' "default engine"
has "$PROV" "\"command\": \"$PS1X golden update pow --root '$ROOT'\"" "command as typed"
has "$PROV" '"git_commit": null' "no repository"
has "$PROV" "\"sha1\": \"$(sha1sum "$TMP/shaders/pow_m8.psh" | cut -c1-40)\"" "shader hash"
has "$PROV" "\"sha1\": \"$(sha1sum "$ROOT/pow/tex.png" | cut -c1-40)\"" "texture hash"
has "$PROV" '"path": "tex.png"' "texture path relative to the case"
expect 0 "check passes, not stale" "$PS1X" golden check pow --root "$ROOT" --engine reference
if grep -q "^stale" "$TMP/out.txt"; then echo "FAILED: stale right after update"; fail=1; fi

# A silent change of engine is refused and writes nothing.
before=$(cat "$ROOT"/pow/ref/*.* | sha1sum)
expect 2 "--engine multipass without --change-engine" "$PS1X" golden update pow --root "$ROOT" --engine multipass
has "$TMP/out.txt" "--change-engine" "the refusal names the flag"
[ "$(cat "$ROOT"/pow/ref/*.* | sha1sum)" = "$before" ] || { echo "FAILED: a refused update wrote"; fail=1; }
expect 2 "--change-engine without --engine" "$PS1X" golden update pow --root "$ROOT" --change-engine
expect 1 "--engine multipass --change-engine" "$PS1X" golden update pow --root "$ROOT" --engine multipass --change-engine
has "$PROV" '"engine": "multipass"' "changed engine recorded"
expect 2 "then update without --engine (reference) is a change too" "$PS1X" golden update pow --root "$ROOT"
expect 1 "back to reference" "$PS1X" golden update pow --root "$ROOT" --engine reference --change-engine
has "$PROV" '"engine": "reference"' "engine back to reference"

# 2. A changed input (a comment: the images stay the same) makes the reference stale.
echo "; a comment" >>"$TMP/shaders/pow_m8.psh"
expect 0 "stale but passing" "$PS1X" golden check pow --root "$ROOT" --engine reference
has "$TMP/out.txt" "stale pow" "stale line"
has "$TMP/out.txt" "shader ../../shaders/pow_m8.psh: changed" "the stale input named"
expect 0 "stale in --json" "$PS1X" golden check pow --root "$ROOT" --engine reference --json
has "$TMP/out.txt" '"stale": true' "--json stale"
printf 'x' >>"$ROOT/pow/tex.png"  # trailing bytes after the PNG's end: same pixels, new hash
expect 0 "a changed texture file" "$PS1X" golden check pow --root "$ROOT" --engine reference
has "$TMP/out.txt" "texture tex.png: changed" "the stale texture named"

# The commit of the case's repository, as git itself reports it.
if command -v git >/dev/null 2>&1; then
  git -C "$TMP" init -q && git -C "$TMP" add -A &&
    git -C "$TMP" -c user.name=t -c user.email=t@example.com commit -qm t || { echo "FAILED: git"; fail=1; }
  expect 1 "update rewrites the stale provenance only" "$PS1X" golden update pow --root "$ROOT"
  has "$TMP/out.txt" "changed provenance.json" "provenance rewritten"
  has "$PROV" "\"git_commit\": \"$(git -C "$TMP" rev-parse HEAD)\"" "git commit"
  expect 0 "not stale after the update" "$PS1X" golden check pow --root "$ROOT" --engine reference
  if grep -q "^stale" "$TMP/out.txt"; then echo "FAILED: stale after update"; fail=1; fi
else
  echo "skipped: git commit (no git)"
fi
exit $fail
