#!/usr/bin/env bash
# End-to-end checks of the shadowlab command line.
#   usage: cli_test.sh SHADOWLAB SHARED_DIR
# Bad input must give one line on stderr, exit status 2, and no output file.
set -uo pipefail
# shellcheck source=/dev/null
source "$(dirname "$0")/checks.sh"
shadowlab=$1
shared=$2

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
grep -q '"fragments_covered":[1-9]' "$work/stdout" && grep -q '"triangles_rasterized":[1-9]' "$work/stdout" && pass ||
  fail "bench depth counts its triangles and fragments per frame"
expect_ok "bench clear" bench --pass clear --width 128 --height 128 --frames 2
grep -q '"pass":"clear"' "$work/stdout" && grep -q '"fragments_covered":0,' "$work/stdout" && pass ||
  fail "bench clear draws nothing"
expect_ok "bench lambert" bench --pass lambert --width 64 --height 64 --frames 1
# The compute bound: 256 items of 1024 floats, 2000 rounds of 4 operations; its checksum is summed
# in a fixed order, so one and two threads print the same one.
for threads in 1 2; do
  expect_ok "bench compute, $threads threads" bench --pass compute --threads "$threads" --frames 1
  grep -o '"compute_checksum":[^,}]*' "$work/stdout" >"$work/checksum-$threads"
  grep -q '"compute_flops":2097152000' "$work/stdout" && pass || fail "bench compute counts its operations"
done
[[ -s $work/checksum-1 ]] && ! grep -q ':0$' "$work/checksum-1" && cmp -s "$work/checksum-1" "$work/checksum-2" && pass \
  || fail "bench compute: the checksum is nonzero and the same for 1 and 2 threads ($(cat "$work"/checksum-*))"
expect_ok "bench technique" bench --technique pcf --set kernel=3 --width 64 --height 64 --frames 1
grep -q '"pass":"frame","technique":"pcf"' "$work/stdout" && pass || fail "bench --technique names the technique"
! grep -q stencil_fill "$work/stdout" && pass || fail "bench pcf has no stencil fill"
expect_ok "bench shadow-volume" bench --technique shadow-volume --width 64 --height 64 --frames 1
grep -q '"stencil_fill_per_pixel":[1-9]' "$work/stdout" && pass || fail "bench shadow-volume prints its fill"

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
expect_error "bench unknown technique" "" bench --technique nope
expect_error "bench parameter without technique" "" bench --set kernel=3
expect_error "bench technique and pass" "" bench --technique pcf --pass depth
expect_error "bench bad parameter" "" bench --technique pcf --set kernel=4

# Output equal to the input: refused, and the input is untouched. These need
# a real scene file: the Khronos box from ../shared, skipped (as the scene
# tests are) on a checkout without it beside.
box=$shared/scenes/box/Box.glb
if [[ -f $box ]]; then
  cp "$box" "$work/box.glb"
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
else
  echo "SKIP: $box is missing: the input-file and scene-positional checks did not run"
fi

# --- shadowlab truth ------------------------------------------------------------
expect_ok "truth" truth --width 96 --height 64 --out "$work/truth"
for f in visibility.exr crossings.exr primary.exr summary.json; do
  [[ -s $work/truth/$f ]] && pass || fail "truth wrote $f"
done
grep -q '"rays_per_second"' "$work/truth/timing.json" && grep -q '"mismatched"' "$work/truth/summary.json" \
  && pass || fail "truth summary holds rays per second and mismatch counts"
for threads in 1 2 3; do
  expect_ok "truth threads $threads" truth --width 64 --height 48 --threads "$threads" --light-radius 0.2 \
    --area-samples 4 --out "$work/truth-t$threads"
done
cmp -s "$work/truth-t1/visibility.exr" "$work/truth-t2/visibility.exr" \
  && cmp -s "$work/truth-t1/visibility.exr" "$work/truth-t3/visibility.exr" \
  && cmp -s "$work/truth-t1/crossings.exr" "$work/truth-t3/crossings.exr" \
  && cmp -s "$work/truth-t1/primary.exr" "$work/truth-t3/primary.exr" \
  && pass || fail "truth output differs between thread counts"
expect_error "truth missing --out" "" truth
expect_error "truth folder without parent" "$work/none/truth" truth --out "$work/none/truth"
: >"$work/a-file"
expect_error "truth --out is a file" "" truth --out "$work/a-file"
expect_error "truth negative radius" "$work/truth-bad" truth --light-radius -1 --out "$work/truth-bad"
expect_error "truth zero samples" "$work/truth-bad" truth --area-samples 0 --out "$work/truth-bad"
expect_error "truth bad light" "$work/truth-bad" truth --light spot:1,2,3 --out "$work/truth-bad"
expect_error "truth missing scene" "$work/truth-bad" truth "$work/missing.glb" --out "$work/truth-bad"
expect_error "truth crossings of a light the scene lacks" "$work/truth-bad" truth --crossings-light 2 --out "$work/truth-bad"
expect_ok "truth crossings of light 1" truth --width 64 --height 48 --crossings-light 1 --out "$work/truth-l1"
grep -q '"crossings_light": 1' "$work/truth-l1/summary.json" && ! cmp -s "$work/truth-l1/crossings.exr" \
  "$work/truth-t1/crossings.exr" && pass || fail "truth --crossings-light 1 counts the sun's crossings"

# --- built-in scenes ---------------------------------------------------------------
for scene in default open-meshes nested-volumes; do
  expect_ok "render builtin:$scene" render "builtin:$scene" --width 48 --height 32 --out "$work/builtin-$scene.png"
done
cmp -s "$work/builtin-default.png" "$work/builtin-open-meshes.png" && fail "built-in scenes differ" || pass
expect_error "unknown built-in scene" "$work/builtin-bad.png" render builtin:nope --out "$work/builtin-bad.png"
grep -q "unknown built-in scene 'nope' (default, open-meshes, nested-volumes, mirrors, mirror-room, boxes, or boxes:N for a box field of about N triangles, N in \[24, 16000000\])" "$work/stderr" && pass \
  || fail "the unknown built-in scene's error lists the names: $(cat "$work/stderr")"

# --- shadowlab diff and sweep ------------------------------------------------------
# A stencil technique's report adds the fill heat map; the judged light's stencil is counted.
expect_ok "diff shadow-volume, nested volumes" diff builtin:nested-volumes --technique shadow-volume --stencil-count triangles \
  --judge-light 0 --width 96 --height 54 --report "$work/diff-volumes"
[[ -s $work/diff-volumes/fill.png ]] && grep -q '<h2>Stencil fill</h2>' "$work/diff-volumes/index.html" \
  && grep -q '"max_per_pixel"' "$work/diff-volumes/metrics.json" && pass || fail "diff shadow-volume shows its fill"
expect_ok "diff shadow-volume judged for the sun" diff --technique shadow-volume --stencil-count triangles \
  --judge-light 1 --fail-count-errors 10 --width 96 --height 54 --report "$work/diff-volumes-sun"
for technique in unshadowed planar-shadow; do
  expect_ok "diff $technique" diff --technique "$technique" --width 96 --height 54 --report "$work/diff-$technique"
  for f in index.html metrics.json technique.png truth.png errors.png; do
    [[ -s $work/diff-$technique/$f ]] && pass || fail "diff $technique wrote $f"
  done
  [[ ! -e $work/diff-$technique/fill.png ]] && pass || fail "diff $technique has no stencil fill"
  grep -q "diff-$technique/index.html" "$work/stdout" && [[ $(wc -l <"$work/stdout") -eq 1 ]] \
    && pass || fail "diff prints one line naming the page: $(cat "$work/stdout")"
  grep -q '"false_total"' "$work/diff-$technique/metrics.json" && grep -q "\"technique\": \"$technique\"" \
    "$work/diff-$technique/metrics.json" && pass || fail "diff $technique metrics.json holds the figures"
  ! grep -q -E 'https?://' "$work/diff-$technique/index.html" && grep -q 'data:image/png;base64,' \
    "$work/diff-$technique/index.html" && pass || fail "diff $technique page is self-contained"
done
# unshadowed lights every pixel: the shadowed ones are false, so --fail-percent 0 fails with 1.
"$shadowlab" diff --technique unshadowed --width 96 --height 54 --report "$work/diff-fail" --fail-percent 0 \
  >/dev/null 2>&1
[[ $? -eq 1 ]] && pass || fail "diff --fail-percent 0 on unshadowed exits 1"
expect_ok "diff --fail-percent 100" diff --technique unshadowed --width 96 --height 54 --report "$work/diff-fail" \
  --fail-percent 100
expect_ok "diff same report again" diff --technique planar-shadow --width 96 --height 54 --report "$work/diff-planar-shadow"
for threads in 1 2; do
  expect_ok "diff threads $threads" diff --technique planar-shadow --width 96 --height 54 --threads "$threads" \
    --report "$work/diff-t$threads"
done
cmp -s "$work/diff-t1/index.html" "$work/diff-t2/index.html" && cmp -s "$work/diff-t1/metrics.json" \
  "$work/diff-t2/metrics.json" && pass || fail "diff report differs between thread counts"
expect_ok "sweep" sweep --technique planar-shadow --param offset_units=-8:0:3 --width 96 --height 54 --quiet \
  --report "$work/sweep"
[[ ! -s $work/stderr ]] && pass || fail "sweep --quiet printed: $(cat "$work/stderr")"
for f in index.html sweep.csv sweep.json; do [[ -s $work/sweep/$f ]] && pass || fail "sweep wrote $f"; done
[[ $(wc -l <"$work/sweep/sweep.csv") -eq 4 ]] && head -1 "$work/sweep/sweep.csv" | grep -q '^offset_units,' \
  && pass || fail "sweep.csv has a header and 3 rows"
grep -q 'new Chart(' "$work/sweep/index.html" && ! grep -q -E '(src|href)="https?:' "$work/sweep/index.html" \
  && pass || fail "sweep page inlines the chart"
expect_ok "sweep with progress" sweep --technique planar-shadow --param offset_factor=-1:1:2 --width 64 --height 36 \
  --report "$work/sweep2"
grep -q "sweep 2/2" "$work/stderr" && pass || fail "sweep shows progress on stderr"

expect_error "diff unknown technique" "$work/rep" diff --technique nope --report "$work/rep"
expect_error "diff unknown parameter" "$work/rep" diff --technique planar-shadow --set nope=1 --report "$work/rep"
expect_error "diff bad parameter value" "$work/rep" diff --technique planar-shadow --set offset_units=x --width 32 \
  --height 32 --report "$work/rep"
expect_error "diff missing report parent" "$work/none/rep" diff --technique unshadowed --report "$work/none/rep"
expect_error "diff report is a file" "" diff --technique unshadowed --report "$work/a-file"
expect_error "diff missing --report" "" diff --technique unshadowed
expect_error "diff bad judged light" "$work/rep" diff --technique unshadowed --judge-light 7 --report "$work/rep"
expect_error "diff bad fail percent" "$work/rep" diff --technique unshadowed --fail-percent 101 --report "$work/rep"
expect_error "diff bad stencil count" "$work/rep" diff --technique unshadowed --stencil-count nope --report "$work/rep"
expect_error "diff missing scene" "$work/rep" diff "$work/missing.glb" --technique unshadowed --report "$work/rep"
expect_error "sweep unknown technique" "$work/rep" sweep --technique nope --param a=0:1:2 --report "$work/rep"
expect_error "sweep unknown parameter" "$work/rep" sweep --technique planar-shadow --param nope=0:1:2 --report "$work/rep"
expect_error "sweep technique without parameters" "$work/rep" sweep --technique unshadowed --param a=0:1:2 \
  --report "$work/rep"
for range in "offset_units=0:1:1" "offset_units=0:1" "offset_units=a:1:3" "offset_units=1:1:3" "offset_units" \
             "offset_units=1" "offset_units=1,1" "offset_units=1,,2"; do
  expect_error "sweep bad range $range" "$work/rep" sweep --technique planar-shadow --param "$range" --report "$work/rep"
done
expect_error "sweep parameter swept twice" "$work/rep" sweep --technique planar-shadow --param offset_units=0:1:2 \
  --param offset_units=0:2:2 --report "$work/rep"
expect_error "sweep parameter also set" "$work/rep" sweep --technique planar-shadow --param offset_units=0:1:2 \
  --set offset_units=3 --report "$work/rep"
expect_error "sweep missing report parent" "$work/none/rep" sweep --technique planar-shadow \
  --param offset_units=0:1:2 --report "$work/none/rep"
expect_ok "sweep value list" sweep --technique shadow-map --param size=64,256 --width 48 --height 27 --quiet \
  --report "$work/sweep-list"
grep -q '"values": \[' "$work/sweep-list/sweep.json" && grep -q '^256,' "$work/sweep-list/sweep.csv" \
  && pass || fail "sweep over a value list"
expect_error "sweep missing --param" "$work/rep" sweep --technique planar-shadow --report "$work/rep"
SHADOWLAB_CHARTJS=$work/no-chart.js expect_error "sweep without Chart.js" "$work/rep" sweep --technique planar-shadow \
  --param offset_units=0:1:2 --width 32 --height 32 --report "$work/rep"

# The truth's area lights: every technique can be judged against soft shadows.
expect_ok "sweep the truth's light radius" sweep --technique unshadowed --param light_radius=0:0.4:2 --width 64 --height 36 \
  --quiet --report "$work/sweep-radius"
grep -q "light_radius" "$work/sweep-radius/sweep.csv" && pass || fail "the sweep CSV names light_radius"
expect_ok "diff against a soft truth" diff --technique planar-shadow --light-radius 0.3 --area-samples 4 --width 64 \
  --height 36 --report "$work/diff-soft"
grep -q '"truth light_radius": "0.3"' "$work/diff-soft/metrics.json" && pass || fail "metrics name the truth's light radius"
expect_error "negative light radius" "$work/diff-bad" diff --technique unshadowed --light-radius -1 --report "$work/diff-bad"
expect_error "zero area samples" "$work/diff-bad" diff --technique unshadowed --area-samples 0 --report "$work/diff-bad"
expect_error "negative swept radius" "$work/sweep-bad" sweep --technique unshadowed --param light_radius=-1:1:2 \
  --report "$work/sweep-bad"

# shadow-map (issue 5, first technique of the family).
expect_ok "render shadow-map" render --technique shadow-map --set size=512 --width 64 --height 36 --out "$work/sm.png"
expect_error "shadow-map size 0" "$work/sm0.png" render --technique shadow-map --set size=0 --out "$work/sm0.png"

# compare (issue 5): several techniques against one truth, on one page.
expect_ok "compare three techniques" compare --technique shadow-map --technique pcf --technique raytraced-shadow \
  --set shadow-map:size=256 --set pcf:size=256 --judge-light 1 --width 64 --height 36 --report "$work/compare"
for file in index.html compare.json truth.png shadow-map.png shadow-map-errors.png pcf-errors.png raytraced-shadow.png; do
  [[ -s $work/compare/$file ]] && pass || fail "compare wrote $file"
done
[[ $(grep -c '"technique": "' "$work/compare/compare.json") -ge 3 ]] && pass || fail "compare.json names every technique"
[[ $(grep -c '"truth_computed": true' "$work/compare/compare.json") -eq 1 ]] && pass || fail "compare computes the truth once"
grep -q '"size": "256"' "$work/compare/compare.json" && pass || fail "compare passes TECH:KEY=VALUE to its technique"
[[ $(grep -c '<tr><td>' "$work/compare/index.html") -eq 3 ]] && pass || fail "the compare page has one row per technique"
expect_error "compare an unknown technique" "$work/compare-bad" compare --technique pcf --technique nope \
  --report "$work/compare-bad"
expect_error "compare an unknown parameter" "$work/compare-bad" compare --technique pcf --set pcf:nope=1 \
  --report "$work/compare-bad"
expect_error "compare --set without its technique" "$work/compare-bad" compare --technique pcf --set size=256 \
  --report "$work/compare-bad"
expect_error "compare --set for another technique" "$work/compare-bad" compare --technique pcf \
  --set shadow-map:size=256 --report "$work/compare-bad"
expect_error "compare a technique twice" "$work/compare-bad" compare --technique pcf --technique pcf \
  --report "$work/compare-bad"

# An interrupted run leaves the old file or the whole new one, never a part
# of it: outputs go to a temporary file in the same folder, renamed into
# place. Killed at several moments, before, during and after the write.
expect_ok "reference for the interrupted writes" render --width 1200 --height 900 --out "$work/whole.exr"
for delay in 0.05 0.2 0.4 0.6 0.8 1.0 1.5 2.5; do
  printf 'the user'"'"'s old file' >"$work/kept.exr"
  cp "$work/kept.exr" "$work/old.exr"
  "$shadowlab" render --width 1200 --height 900 --out "$work/kept.exr" >/dev/null 2>&1 </dev/null &
  pid=$!
  sleep "$delay"
  kill -KILL "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  if cmp -s "$work/kept.exr" "$work/old.exr" || cmp -s "$work/kept.exr" "$work/whole.exr"; then pass
  else fail "killed after ${delay}s: the output is neither the old file nor the new one"; fi
done
rm -f "$work"/.kept.exr.tmp-*  # a killed run cannot remove its temporary file

# --- the shadow-volume study script, on two small built-in scenes ------------------
study=$(dirname "$0")/../../tools/shadow_volume_study.sh
if SHADOWLAB=$(realpath "$shadowlab") SHADOWLAB_SHARED=$(realpath "$shared") STUDY_WIDTH=64 STUDY_HEIGHT=36 \
  STUDY_SCENES="open-meshes nested-volumes" bash "$study" "$work/study" >"$work/stdout" 2>"$work/stderr"; then
  grep -q '^zfail-general ' "$work/study/summary.txt" && [[ -s $work/study/index.html ]] \
    && [[ -s $work/study/open-meshes-zfail-general/fill.png ]] && [[ -s $work/study/nested-volumes-zpass-silhouette/index.html ]] \
    && pass || fail "the study wrote its reports and summary"
  # The uncorrected z-pass inside two volumes is the study's one badly false row.
  awk '/== nested-volumes/ { on = 1 } on && $1 == "zpass-general-uncorrected" { exit !($3 > 50) }' \
    "$work/study/summary.txt" && pass || fail "the study shows z-pass without the eye correction failing"
else
  fail "shadow_volume_study.sh: $(head -c 300 "$work/stderr")"
fi
SHADOWLAB=$(realpath "$shadowlab") STUDY_SCENES=nope bash "$study" "$work/study-bad" >/dev/null 2>"$work/stderr"
[[ $? -eq 2 ]] && grep -q "unknown scene 'nope'" "$work/stderr" && [[ ! -e $work/study-bad ]] && pass \
  || fail "the study refuses an unknown scene and writes nothing"

# --- reflections: the diff's reflection figures and pictures, bad parameters, the study --
if "$shadowlab" diff builtin:mirrors --technique planar-reflection --set method=camera --set shadows=raytraced-shadow \
  --width 96 --height 54 --report "$work/mirror" >/dev/null 2>"$work/stderr"; then
  grep -q '"mirror_pixels": [1-9]' "$work/mirror/metrics.json" && [[ -s $work/mirror/reflection_errors.png ]] \
    && [[ -s $work/mirror/truth_reflection.png ]] && grep -q 'Reflections' "$work/mirror/index.html" && pass \
    || fail "diff of planar-reflection writes its reflection figures and pictures"
else
  fail "diff of planar-reflection: $(head -c 300 "$work/stderr")"
fi
out="$work/mirror-bad.png"
expect_error "planar-reflection: non-planar mirror" "$out" render builtin:mirrors --technique planar-reflection \
  --set mirror=sphere --width 32 --height 32 --out "$out"
expect_error "planar-reflection: unknown method" "$out" render builtin:mirrors --technique planar-reflection \
  --set method=bent --width 32 --height 32 --out "$out"
expect_error "planar-reflection: reflection as shadows" "$out" render builtin:mirrors --technique planar-reflection \
  --set shadows=planar-reflection --width 32 --height 32 --out "$out"
expect_error "--reflection-threshold 0" "$work/mirror-bad" diff builtin:mirrors --technique planar-reflection \
  --reflection-threshold 0 --width 32 --height 32 --report "$work/mirror-bad"
reflection_study=$(dirname "$0")/../../tools/reflection_study.sh
if SHADOWLAB=$(realpath "$shadowlab") STUDY_WIDTH=64 STUDY_HEIGHT=36 STUDY_SCENES=mirrors \
  bash "$reflection_study" "$work/rstudy" >"$work/stdout" 2>"$work/stderr"; then
  awk '$1 == "planar-geometry" { found = ($2 > 100) } END { exit !found }' "$work/rstudy/summary.txt" \
    && [[ -s $work/rstudy/index.html ]] && [[ -s $work/rstudy/mirrors-planar-camera/reflection.png ]] && pass \
    || fail "the reflection study wrote its reports and summary"
else
  fail "reflection_study.sh: $(head -c 300 "$work/stderr")"
fi

summary "cli"
