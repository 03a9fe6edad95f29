# Validation and message cases of hostile.sh (sourced; uses its helpers run, one_line, absent).

# edit_json IN OUT PYTHON: OUT = IN with the Python statement applied to the dict `j`.
edit_json() {
  python3 - "$1" "$2" "$3" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
exec(sys.argv[3])
json.dump(j, open(sys.argv[2], "w"))
PY
}

case_pow_n_limits() {
  # What `pow fit` rejects, `pow table` rejects with the same message (no header-only success).
  local n want
  for n in -3 0; do
    run 2 "$PS1X" pow fit --n "$n" --m 1
    want=$(cat err.txt)
    run 2 "$PS1X" pow table --n "$n" --m 1
    [ "$(cat err.txt)" = "$want" ] || failed "table --n $n: '$(cat err.txt)' differs from fit's '$want'"
    [ -s out.txt ] && failed "table --n $n printed a table"
  done
  run 2 "$PS1X" pow fit --n 4 --m 8
  want=$(cat err.txt)
  run 2 "$PS1X" pow table --n 4 --m 8
  [ "$(cat err.txt)" = "$want" ] || failed "table --n 4 --m 8: '$(cat err.txt)' differs from '$want'"
  run 2 "$PS1X" pow table --n 8:116:1e-7
  one_line "at most 100000 steps"
}

case_scene_degenerate() {
  local scene=$SRC/fixtures/scenes/spotlight.json
  edit_json "$scene" eye.json 'j["camera"]["target"] = j["camera"]["eye"]'
  run 2 "$PS1X" render eye.json -o x.png
  one_line "camera.target: expected a point other than camera.eye"
  edit_json "$scene" up.json 'j["camera"]["up"] = [j["camera"]["target"][i] - j["camera"]["eye"][i] for i in range(3)]'
  run 2 "$PS1X" render up.json -o x.png
  one_line "camera.up: expected a direction not parallel to the view"
  edit_json "$scene" light.json 'j["lights"] = [{"direction": [0, 0, 0]}]'
  run 2 "$PS1X" render light.json -o x.png
  one_line "lights\[0\].direction: expected a non-zero vector"
  absent x.png
}

case_messages() {
  local scene=$SRC/fixtures/scenes/spotlight.json
  # An error at the scene's root names it.
  echo '[]' >root.json
  run 2 "$PS1X" render root.json -o x.png
  one_line "S002\]: \(top level\): expected an object"
  # A number beyond double range: the key path, not an internal error.
  sed 's/"fov": 45/"fov": 1e400/' "$scene" >big.json
  run 2 "$PS1X" render big.json -o x.png
  one_line "camera.fov: the number 1e400 is out of range"
  grep -q "internal error" err.txt && failed "internal error"
  # A bad --profile file is blamed, not the scene.
  echo '{' >bad.json
  run 2 "$PS1X" render "$scene" --profile bad.json -o x.png
  one_line "^ps1x: error: --profile: .*bad.json"
  # pow texture -o b.exr: 8-bit A' does not go into EXR; the advice names 8-bit formats.
  run 2 "$PS1X" pow texture --n 20 --m 8 -o b.exr
  one_line "use .png or .tif for 8-bit pixels"
  absent b.exr
  absent x.png
  # fmt on an invalid shader exits 1, as check does.
  printf 'ps.1.1\nfrob r0, v0\n' >bad.psh
  run 1 "$PS1X" check bad.psh
  run 1 "$PS1X" fmt bad.psh
}

case_golden_corrupt_index() {
  mkdir -p golden shaders
  cp "$SRC/fixtures/shaders/pow_m8.psh" shaders/
  cp -r "$SRC/fixtures/golden/pow_m8_nv2x" golden/pow
  run 0 "$PS1X" golden check pow --root golden --engine reference
  echo '{"stages": [' >golden/pow/ref/stages/index.json
  run 2 "$PS1X" golden check pow --root golden --engine reference
  grep -q "index.json" out.txt err.txt || failed "the corrupt index is not named"
}

case_one_line_errors() {
  run 2 "$PS1X" pow frob
  one_line "^ps1x: error: pow: unknown subcommand 'frob'; expected one of: .*table"
  run 2 "$PS1X" run --no-such-flag x.psh
  one_line "^ps1x: error: "
  # libpng's own "libpng error:" line is not printed: one ps1x line only.
  head -c 100 "$SRC/fixtures/golden/pow_m8_nv2x/ref/final.png" >cut.png
  run 2 "$PS1X" run "$SH" --size 8x8 --texture 0=cut.png
  one_line "^ps1x: error: --texture: .*cut.png.*corrupt"
}
