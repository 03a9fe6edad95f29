# Sourced by the golden_cli.* scripts: `expect CODE DESCRIPTION COMMAND...` runs COMMAND with its
# output in $TMP/out.txt and sets fail=1 (printing the output) when its exit code is not CODE.
fail=0
expect() {
  code=$1; what=$2; shift 2
  "$@" >"$TMP/out.txt" 2>&1
  got=$?
  if [ "$got" -ne "$code" ]; then
    echo "FAILED: $what: expected exit $code, got $got"; cat "$TMP/out.txt"; fail=1
  else
    echo "ok: $what (exit $got)"
  fi
}
