#!/usr/bin/env bash
# Determinism gate (issue 4): the default scene, the mirror scene (its reflection
# techniques) and the zdm2 arena give the
# same bytes for 1, 2 and 7 threads and across two runs: the image and every
# AOV of every technique, the truth's buffers, and the diff's metrics and
# images. A technique added to the registry is gated without a change here.
#   usage: determinism_gate.sh SHADOWLAB SHARED_DIR
set -uo pipefail
# shellcheck source=/dev/null
source "$(dirname "$0")/checks.sh"
shadowlab=$1
shared=$2

# same DIR_A DIR_B WHAT: every file in A has an identical twin in B, and B no
# other file; timing.json alone holds what varies (seconds, thread count).
same() {
  if diff -rq --exclude=timing.json "$1" "$2" >"$work/difference"; then pass
  else fail "$3: $(head -3 "$work/difference")"; fi
}

# Runs "$@" once per run label (t1, t2, t7, t1-again), each into $work/<label>/ (given as $out).
runs() {
  local label threads
  for label in t1 t2 t7 t1-again; do
    threads=${label#t}
    threads=${threads%-again}
    mkdir -p "$work/$label"
    out=$work/$label "$@" --threads "$threads" >/dev/null 2>"$work/stderr" </dev/null \
      || fail "$* --threads $threads: $(head -c 300 "$work/stderr")"
  done
}

scenes=(default builtin:mirrors)
[[ -f $shared/scenes/sauerbraten_zdm2/zdm2.glb ]] && scenes+=("$shared/scenes/sauerbraten_zdm2/zdm2.glb") \
  || echo "note: zdm2 not found under $shared; gating the default scene only"
techniques=$("$shadowlab" techniques | grep -oE '^[a-z][a-z0-9-]*' | sort -u)
# The mirror scene gates what only it exercises: the reflection techniques.
reflection_techniques=$(grep -xE 'planar-reflection|environment-map|parallax-cube-map' <<<"$techniques")

for scene in "${scenes[@]}"; do
  name=$(basename "$scene" .glb)
  sceneArgs=()
  [[ $scene == default ]] || sceneArgs=("$scene")
  rm -rf "$work"/t*
  gated=$techniques
  [[ $scene == builtin:mirrors ]] && gated=$reflection_techniques
  for technique in $gated; do
    render() {
      local d=$out/$technique
      mkdir -p "$d"
      "$shadowlab" render "${sceneArgs[@]}" --technique "$technique" --width 240 --height 135 --out "$d/image.exr" \
        --aov "depth=$d/depth.exr,stencil=$d/stencil.png,shadow=$d/shadow.exr,position=$d/position.exr,normal=$d/normal.exr" "$@"
    }
    runs render
    diffReport() {
      "$shadowlab" diff "${sceneArgs[@]}" --technique "$technique" --width 120 --height 68 --report "$out/diff-$technique" "$@"
    }
    runs diffReport
  done
  truth() { "$shadowlab" truth "${sceneArgs[@]}" --width 120 --height 68 --light-radius 0.1 --area-samples 4 --out "$out/truth" "$@"; }
  runs truth
  for label in t2 t7 t1-again; do same "$work/t1" "$work/$label" "$name: t1 against $label"; done
done

summary "determinism"
