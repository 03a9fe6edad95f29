#!/usr/bin/env bash
# One hostile case (see CMakeLists.txt): hostile.sh PS1X SOURCE_DIR CASE. Exit 0 when every
# check of the case holds; each failed check prints one "FAILED:" line.
set -u
PS1X=$1
SRC=$2
CASE=$3
SH=$SRC/fixtures/shaders/ps11_modulate.psh
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
fail=0
failed() { echo "FAILED: $*"; fail=1; }

# run CODE CMD...: runs CMD with stdout in out.txt, stderr in err.txt; checks the exit code.
run() {
  local code=$1
  shift
  "$@" >out.txt 2>err.txt
  got=$?
  [ "$got" -eq "$code" ] || { failed "exit $got, expected $code: $*"; cat err.txt; }
}
# one_line PATTERN: stderr is exactly one line, "ps1x: error: ..." or "file: error[...]", matching PATTERN.
one_line() {
  local n
  n=$(wc -l <err.txt)
  [ "$n" -eq 1 ] || { failed "expected one line on stderr, found $n:"; cat err.txt; }
  grep -Eq -- "$1" err.txt || { failed "stderr does not match '$1':"; cat err.txt; }
}
# no_temps: no temporary file (".NAME.tmpPID_N...") anywhere under the folder.
no_temps() {
  local left
  left=$(find . -name '.*.tmp*' | head -3)
  [ -z "$left" ] || failed "temporary files left: $left"
}
# unchanged FILE SUM: FILE still has checksum SUM.
unchanged() { [ "$(cksum <"$1")" = "$2" ] || failed "$1 was changed"; }
absent() { [ ! -e "$1" ] || failed "$1 was created"; }
png_magic() { [ "$(head -c 4 "$1" | od -An -c | tr -d ' ')" = "211PNG" ] || failed "$1 is not a PNG"; }

small() { "$PS1X" run "$SH" --size 8x8 --texture 0=checker:1 "$@"; }

case_png_write_full_disk() {
  # A file-size limit with SIGXFSZ ignored: writes fail with EFBIG. The old file must survive.
  small -o keep.png >/dev/null || failed "setup"
  local sum
  sum=$(cksum <keep.png)
  (trap '' XFSZ; ulimit -f 20; run 2 "$PS1X" run "$SH" --size 2048x2048 --texture 0=checker:1 -o keep.png; one_line "file too large"; exit $fail) || fail=1
  unchanged keep.png "$sum"
  (trap '' XFSZ; ulimit -f 20; run 2 "$PS1X" pow texture --n 20 --m 8 --size 2048x2048 -o keep.png; one_line "file too large"; exit $fail) || fail=1
  unchanged keep.png "$sum"
  (trap '' XFSZ; ulimit -f 20; run 2 "$PS1X" run "$SH" --size 2048x2048 --texture 0=checker:1 -o new.exr; one_line "cannot write"; exit $fail) || fail=1
  absent new.exr
  no_temps
}

case_plot_no_shell() {
  # A name full of shell syntax is only a name: no command runs, gnuplot gets it as an argument.
  cat >fake-gnuplot <<'G'
#!/bin/sh
printf '%s\n' "$@" >args.txt
exit 3
G
  chmod +x fake-gnuplot
  run 2 "$PS1X" bench --quick --engines reference --profiles nv2x --m 1 --repeats 1 --size 8x8 \
    --gnuplot ./fake-gnuplot --plot "a b'\$(touch PWNED)\`touch PWNED2\`'.png"
  one_line "fake-gnuplot failed \(status 3\)"
  absent PWNED
  absent PWNED2
  [ "$(wc -l <args.txt)" -eq 1 ] || failed "gnuplot got more than one argument"
  grep -q 'touch' args.txt && failed "gnuplot's argument holds the user's name"
  absent "a b'\$(touch PWNED)\`touch PWNED2\`'.png"
  no_temps
}

case_plot_extension() {
  run 2 "$PS1X" bench --quick --engines reference --profiles nv2x --m 1 --repeats 1 --size 8x8 --plot a.xyz
  one_line "use a .png name"
  absent a.xyz
}

case_output_fifo() {
  # -o onto a FIFO writes the PNG through it; the FIFO stays a FIFO.
  mkfifo pipe.png
  cat pipe.png >got.bin &
  local reader=$!
  run 0 small -o pipe.png
  wait "$reader"
  [ -p pipe.png ] || failed "pipe.png is no longer a FIFO"
  png_magic got.bin
  no_temps
}

case_output_symlink() {
  # -o onto a symbolic link writes the file it names (atomically); the link stays a link.
  mkdir real
  small -o real/target.png >/dev/null || failed "setup"
  local sum
  sum=$(cksum <real/target.png)
  ln -s real/target.png link.png
  run 0 "$PS1X" run "$SH" --size 16x16 --texture 0=checker:2 -o link.png
  [ -L link.png ] || failed "link.png is no longer a symbolic link"
  [ "$(cksum <real/target.png)" != "$sum" ] || failed "the link's target was not rewritten"
  png_magic real/target.png
  # A dangling link: its target is created.
  ln -s real/new.png dangling.png
  run 0 small -o dangling.png
  [ -L dangling.png ] && [ -f real/new.png ] || failed "the dangling link's target was not created"
  no_temps
}

case_output_char_device() {
  # A character device made in the temporary folder (as root; else this case checks /dev/null
  # through a link, which writes nothing anywhere).
  if mknod null c 1 3 2>/dev/null; then
    ln -s null dev.png
  else
    echo "note: mknod not permitted, using a link to /dev/null"
    ln -s /dev/null dev.png
  fi
  run 0 small -o dev.png
  [ -c dev.png ] || failed "the device was replaced"
  no_temps
  [ -z "$(find /tmp -maxdepth 1 -name '.dev.tmp*' 2>/dev/null | head -1)" ] || failed "temporary left in /tmp"
}

case_output_directory_and_loop() {
  mkdir out.png
  run 2 small -o out.png
  one_line "cannot write 'out.png': is a directory$"
  ln -s b.png a.png
  ln -s a.png b.png
  run 2 small -o a.png
  one_line "symbolic link loop"
  run 2 "$PS1X" check a.png
  one_line "symbolic link loop"
  no_temps
}

case_json_depth() {
  python3 -c "print('[' * 100000)" >deep.json
  run 2 "$PS1X" render deep.json -o x.png
  one_line "nested more than 64 levels deep"
  [ "$(wc -c <err.txt)" -lt 300 ] || failed "the message is not short"
  absent x.png
  run 2 small --profile deep.json
  one_line "nested more than 64 levels deep"
  # A key holding a line break (found by the scene fuzz target) cannot break a message in two:
  # every line of the report is a diagnostic of the file.
  printf '{"size": [8, 8], "a\\nb": 1, "objects": []}' >key.json
  run 2 "$PS1X" render key.json -o x.png
  grep -qv '^key.json: error\[' err.txt && { failed "a message spans lines:"; cat err.txt; }
  printf '[{"a\n": [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[' >key2.json
  run 2 "$PS1X" render key2.json -o x.png
  one_line "nested more than 64 levels deep"
  mkdir -p golden/deep && cp deep.json golden/deep/case.json
  run 2 "$PS1X" golden check deep --root golden --engine reference
  grep -q "case.json: .*nested more than 64 levels deep" out.txt || { failed "golden:"; cat out.txt; }
}

# A PNG whose header claims W x H (8-bit RGBA) and whose pixel data is a few bytes.
fake_png() {
  python3 - "$1" "$2" "$3" <<'PY'
import struct, sys, zlib
w, h, path = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
def chunk(t, d):
    return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xffffffff)
data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0))
data += chunk(b"IDAT", zlib.compress(b"\0" * 64)) + chunk(b"IEND", b"")
open(path, "wb").write(data)
PY
}

case_image_dimensions() {
  fake_png 30000 30000 huge.png
  [ "$(wc -c <huge.png)" -lt 300 ] || failed "setup"
  run 2 timeout 20 "$PS1X" run "$SH" --size 8x8 --texture 0=huge.png
  one_line "30000x30000 is larger than the limit of 16384 pixels per side"
  run 2 timeout 20 "$PS1X" pow texture --n-map huge.png --m 8 -o t.png
  one_line "30000x30000 is larger than the limit"
  absent t.png
  fake_png 10000 10000 wide.png
  run 2 timeout 20 "$PS1X" run "$SH" --size 8x8 --texture 0=wide.png
  one_line "100000000 pixels, more than the limit of 67108864"
}

case_unbounded_inputs() {
  run 2 timeout 20 "$PS1X" check /dev/zero
  one_line "larger than the limit of 1048576 bytes"
  run 2 timeout 20 "$PS1X" run "$SH" --size 8x8 --texture 0=/dev/zero
  one_line "not a regular file"
  run 2 timeout 20 sh -c "yes | '$PS1X' check /dev/stdin"
  one_line "larger than the limit"
  # A shader from a pipe within the limit is read.
  run 0 sh -c "cat '$SH' | '$PS1X' check /dev/stdin"
}

case_dump_all_or_nothing() {
  # The dump cannot be written (its parent is read-only for the contact sheet: use a file as the
  # parent instead, which fails for root too): neither final.png nor the dump folder appears.
  touch notadir
  run 2 small -o final.png --dump notadir/dump
  one_line "dump"
  absent final.png
  # A successful run leaves both.
  run 0 small -o final.png --dump d1
  [ -f final.png ] && [ -f d1/manifest.json ] || failed "outputs missing after success"
  # The rerun is refused without changing anything.
  local sum
  sum=$(cksum <final.png)
  run 2 "$PS1X" run "$SH" --size 16x16 --texture 0=checker:1 -o final.png --dump d1
  one_line "already exists"
  unchanged final.png "$sum"
  # render: the same for a scene's image and its per-object dumps.
  local scene=$SRC/fixtures/scenes/spotlight.json
  run 2 "$PS1X" render "$scene" --size 32x32 --engine reference -o r.png --dump notadir/rd
  one_line "dump"
  absent r.png
  run 0 "$PS1X" render "$scene" --size 32x32 --engine reference -o r.png --dump rd
  [ -f r.png ] && [ -f rd/render.json ] || failed "render outputs missing after success"
  no_temps
}

case_dump_race() {
  # Four runs race for one new dump folder: exactly one wins, the others say "already exists".
  local i
  for i in 1 2 3 4; do
    (small --dump race >/dev/null 2>"err$i.txt"; echo $? >"rc$i.txt") &
  done
  wait
  local wins
  wins=$(cat rc1.txt rc2.txt rc3.txt rc4.txt | grep -c '^0$')
  [ "$wins" -eq 1 ] || failed "$wins of 4 runs succeeded, expected exactly 1"
  for i in 1 2 3 4; do
    if [ "$(cat "rc$i.txt")" != 0 ]; then
      [ "$(cat "rc$i.txt")" = 2 ] || failed "run $i exited $(cat "rc$i.txt")"
      grep -q "already exists" "err$i.txt" || { failed "run $i:"; cat "err$i.txt"; }
    fi
  done
  [ -f race/manifest.json ] || failed "the winner's dump is incomplete"
  no_temps
}

case_signal_cleanup() {
  # A signal while a run's outputs are being made removes its temporary files and folders: the
  # run is signalled as soon as its dump folder is claimed (a temporary folder exists) and dies by
  # the signal (exit 128 + N), leaving neither outputs nor temporaries. The signal's default
  # action is restored first (a background job of a script starts with SIGINT ignored).
  local sig rc k pid
  for sig in INT TERM XFSZ; do
    python3 -c 'import os, signal, sys
for s in (signal.SIGINT, signal.SIGTERM, signal.SIGXFSZ): signal.signal(s, signal.SIG_DFL)
os.execvp(sys.argv[1], sys.argv[1:])' "$PS1X" run "$SH" --size 2048x2048 --texture 0=checker:1 \
      -o big.exr --dump "dump$sig" >/dev/null 2>&1 &
    pid=$!
    for k in $(seq 1 600); do
      [ -n "$(find . -name ".dump$sig.tmp*" | head -1)" ] && break
      sleep 0.01
    done
    kill -s "$sig" "$pid"
    wait "$pid"
    rc=$?
    [ "$rc" -gt 128 ] || failed "$sig: exit $rc, expected death by the signal"
    no_temps
    absent big.exr
    absent "dump$sig"
  done
}

case_stdout_errors() {
  [ -w /dev/full ] || { echo "note: no /dev/full here"; return; }
  run 2 sh -c "'$PS1X' fmt '$SH' >/dev/full"
  one_line "cannot write the output to stdout"
  run 2 sh -c "'$PS1X' check '$SH' --json >/dev/full"
  one_line "cannot write the output to stdout"
  run 2 sh -c "'$PS1X' profiles --json >/dev/full"
  one_line "cannot write the output to stdout"
}

case_keep_mode() {
  small -o keep.png >/dev/null
  chmod 600 keep.png
  run 0 small -o keep.png
  [ "$(stat -c %a keep.png)" = 600 ] || failed "mode became $(stat -c %a keep.png)"
  printf 'ps.1.1\nmov r0, v0\n' >s.psh
  cp s.psh f.psh && chmod 640 f.psh
  run 0 "$PS1X" fmt s.psh -o f.psh
  [ "$(stat -c %a f.psh)" = 640 ] || failed "fmt -o: mode became $(stat -c %a f.psh)"
}

[ -f "$SRC/tests/hostile/cases_validation.sh" ] && source "$SRC/tests/hostile/cases_validation.sh"

if ! declare -F "case_$CASE" >/dev/null; then
  echo "hostile.sh: no case '$CASE'"
  exit 2
fi
"case_$CASE"
exit $fail
