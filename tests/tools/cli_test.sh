#!/usr/bin/env bash
# End-to-end checks of the shadowlab command line.
#   usage: cli_test.sh SHADOWLAB SHARED_DIR
# Bad input must give one line on stderr, exit status 2, and no output file.
set -uo pipefail
shadowlab=$1
shared=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0

pass() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL: $*"; }

# expect_error NAME OUTPUT_FILE ARGS...: exit 2, one stderr line, no OUTPUT_FILE.
expect_error() {
  local name=$1 out=$2
  shift 2
  "$shadowlab" "$@" >"$work/stdout" 2>"$work/stderr" </dev/null
  local status=$?
  local lines
  lines=$(wc -l <"$work/stderr")
  if [[ $status -ne 2 ]]; then fail "$name: exit $status, expected 2 ($(head -c 300 "$work/stderr"))"; return; fi
  if [[ $lines -ne 1 ]]; then fail "$name: $lines stderr lines, expected 1: $(cat "$work/stderr")"; return; fi
  if [[ -n $out && -e $out ]]; then fail "$name: output $out was created"; return; fi
  if compgen -G "$work/*.tmp*" >/dev/null; then fail "$name: a temporary file was left"; return; fi
  pass
}

expect_ok() {
  local name=$1
  shift
  if "$shadowlab" "$@" >"$work/stdout" 2>"$work/stderr" </dev/null; then pass; else fail "$name: exit $? ($(cat "$work/stderr"))"; fi
}

# --- What works -------------------------------------------------------------
expect_ok version --version
grep -q "shadowlab" "$work/stdout" && pass || fail "version prints the name"
expect_ok help --help
expect_ok techniques techniques
grep -q "^unshadowed" "$work/stdout" && grep -q "^planar-shadow" "$work/stdout" && grep -q "plane=" "$work/stdout" \
  && pass || fail "techniques lists both techniques and their parameters"

for technique in unshadowed planar-shadow; do
  expect_ok "render $technique" render --technique "$technique" --width 160 --height 90 --out "$work/$technique.png" \
    --aov "depth=$work/$technique-depth.exr,stencil=$work/$technique-stencil.png,shadow=$work/$technique-shadow.exr,position=$work/$technique-position.exr,normal=$work/$technique-normal.exr"
  for f in "$technique.png" "$technique-depth.exr" "$technique-stencil.png" "$technique-shadow.exr" \
           "$technique-position.exr" "$technique-normal.exr"; do
    [[ -s $work/$f ]] && pass || fail "render $technique wrote $f"
  done
  # Same bytes for any thread count.
  for threads in 1 2 3; do
    expect_ok "threads $threads" render --technique "$technique" --width 160 --height 90 --threads "$threads" \
      --out "$work/$technique-t$threads.exr"
  done
  cmp -s "$work/$technique-t1.exr" "$work/$technique-t2.exr" && cmp -s "$work/$technique-t1.exr" "$work/$technique-t3.exr" \
    && pass || fail "$technique output differs between thread counts"
done
expect_ok "camera and light flags" render --technique planar-shadow --width 64 --height 48 --eye 8,6,8 --target 0,0,0 \
  --up 0,1,0 --fov 50 --near 0.5 --far 100 --light point:2,8,1 --light directional:-0.3,-1,-0.2 --out "$work/flags.png"
expect_ok "infinite far" render --width 32 --height 32 --far inf --out "$work/inf.png"
expect_ok "debug pixel" render --technique planar-shadow --width 64 --height 48 --debug-pixel 30,40 --out "$work/debug.png"
grep -q "debug: batch 0: pixel (30, 40)" "$work/stderr" && grep -q "covered" "$work/stderr" && pass || fail "--debug-pixel traces"
expect_error "debug pixel outside" "$work/debug2.png" render --width 64 --height 48 --debug-pixel 64,0 --out "$work/debug2.png"
expect_error "debug pixel malformed" "$work/debug2.png" render --width 64 --height 48 --debug-pixel 3 --out "$work/debug2.png"
expect_ok "bench depth" bench --pass depth --width 128 --height 128 --frames 2
grep -q '"median_ms"' "$work/stdout" && grep -q '"pass":"depth"' "$work/stdout" && pass || fail "bench prints a JSON line"
expect_ok "bench lambert" bench --pass lambert --width 64 --height 64 --frames 1

# --- Bad input ----------------------------------------------------------------
out=$work/bad.png
expect_error "unknown technique" "$out" render --technique nope --out "$out"
expect_error "unknown parameter" "$out" render --technique planar-shadow --set nope=1 --out "$out"
expect_error "malformed --set" "$out" render --technique planar-shadow --set plane --out "$out"
expect_error "parameter not a number" "$out" render --technique planar-shadow --set offset_units=abc --out "$out"
expect_error "unknown receiver" "$out" render --technique planar-shadow --set plane=nothing --out "$out"
expect_error "zero width" "$out" render --width 0 --out "$out"
expect_error "negative height" "$out" render --height -5 --out "$out"
expect_error "width beyond the limit" "$out" render --width 16385 --out "$out"
expect_error "unknown flag" "$out" render --frobnicate --out "$out"
expect_error "no subcommand" "" 
expect_error "unknown subcommand" "" paint
expect_error "missing --out" "" render
expect_error "bad extension" "$work/bad.jpg" render --out "$work/bad.jpg"
expect_error "missing folder" "$work/none/bad.png" render --out "$work/none/bad.png"
expect_error "bad vector" "$out" render --eye 1,2 --out "$out"
expect_error "bad number" "$out" render --eye 1,x,3 --out "$out"
expect_error "bad fov" "$out" render --fov 0 --out "$out"
expect_error "far before near" "$out" render --near 5 --far 1 --out "$out"
expect_error "bad light" "$out" render --light spot:1,2,3 --out "$out"
expect_error "zero light direction" "$out" render --light directional:0,0,0 --out "$out"
expect_error "unknown aov" "$out" render --out "$out" --aov "albedo=$work/a.exr"
expect_error "aov wrong extension" "$out" render --out "$out" --aov "depth=$work/d.png"
expect_error "aov same as out" "$out" render --out "$out" --aov "depth=$out"
expect_error "missing scene" "$out" render "$work/missing.glb" --out "$out"
: >"$work/empty.glb"
expect_error "zero-byte scene" "$out" render "$work/empty.glb" --out "$out"
printf 'glTF\002\000\000\000\377\377\377\377' >"$work/truncated.glb"
expect_error "truncated glb" "$out" render "$work/truncated.glb" --out "$out"
echo '{"asset": {"version": "2.0"}, "meshes": [' >"$work/broken.gltf"
expect_error "JSON syntax error" "$out" render "$work/broken.gltf" --out "$out"
expect_error "bad bench pass" "" bench --pass nope
expect_error "bad frame count" "" bench --frames 0

# Output equal to the input: refused, and the input is untouched.
cp "$shared/scenes/box/Box.glb" "$work/box.glb"
sum=$(sha256sum <"$work/box.glb")
expect_error "output is the input" "" render "$work/box.glb" --out "$work/box.glb"
[[ $(sha256sum <"$work/box.glb") == "$sum" ]] && pass || fail "input file was changed"
cp "$work/box.glb" "$work/box-scene.exr"
expect_error "output is the input, same extension" "" render "$work/box-scene.exr" --out "$work/box-scene.exr"
grep -q "input" "$work/stderr" && pass || fail "the message names the input: $(cat "$work/stderr")"
[[ $(sha256sum <"$work/box-scene.exr") == "$sum" ]] && pass || fail "input file was changed"
# An existing output is replaced whole, never left half-written.
expect_ok "render box" render "$work/box.glb" --width 32 --height 32 --out "$work/box.png"
# Repeatable flags take one value each: the scene after them is still the scene.
expect_ok "scene after --light and --set" render --technique planar-shadow --light point:1,5,1 --set offset_units=-2 \
  "$work/box.glb" --width 32 --height 32 --out "$work/box2.png"
grep -q "no camera in scene" "$work/stderr" && pass || fail "the scene positional was taken by --light"

echo "cli: $passed passed, $failed failed"
[[ $failed -eq 0 ]]
