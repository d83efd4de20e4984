#!/usr/bin/env bash
# The shadow-volume study: for every scene of issue 6, the diff report of
# every counting method (z-pass with and without the eye correction, z-fail,
# mixed) with every volume geometry (per triangle, silhouette, general), and
# of culling and clamping, each judged against the Embree truth pixel for
# pixel and count for count. Writes OUT_DIR/index.html linking every report,
# and OUT_DIR/summary.txt: per scene and configuration the judged pixels,
# the false percentage, the stencil count errors (all, and those at a count
# edge, where a face grazes the pixel) and the stencil fill (fragments per
# pixel, every light).
#   usage: tools/shadow_volume_study.sh [OUT_DIR]   (default out/shadow-volumes in the checkout)
# Environment: SHADOWLAB (the binary, default build/tools/shadowlab),
# SHADOWLAB_SHARED (the shared folder, default ../shared), STUDY_WIDTH and
# STUDY_HEIGHT (default 640 x 360), STUDY_SCENES (a subset of the scene
# names below, space-separated).
set -euo pipefail
[[ $# -le 1 ]] || { echo "usage: shadow_volume_study.sh [OUT_DIR]" >&2; exit 2; }
out=${1:+$(realpath -m "$1")}  # a given folder is relative to where the script is run
cd "$(dirname "$0")/.."
out=${out:-out/shadow-volumes}
shadowlab=${SHADOWLAB:-build/tools/shadowlab}
shared=${SHADOWLAB_SHARED:-../shared}
width=${STUDY_WIDTH:-640}
height=${STUDY_HEIGHT:-360}
[[ -x $shadowlab ]] || { echo "shadow_volume_study: $shadowlab is not built" >&2; exit 2; }
# shellcheck source=tools/study_common.sh
source tools/study_common.sh

# The scenes: the view and the judged light (whose stencil is checked).
zdm2="$shared/scenes/sauerbraten_zdm2/zdm2.glb"
all_scenes=(default-lamp default-sun lamp-behind zdm2-arena zdm2-inside nested-volumes near-plane open-meshes)
declare -A view=(
  # The default scene: a point lamp (light 0, inside the view frustum) and a sun (light 1);
  # then a point light behind the camera.
  [default-lamp]="--judge-light 0"
  [default-sun]="--judge-light 1"
  [lamp-behind]="--light point:0,10,17 --judge-light 0"
  # The zdm2 arena: open, non-manifold level geometry, from above and from
  # inside (the eye in two volumes of the sun).
  [zdm2-arena]="$zdm2 --eye 0,700,500 --target 0,0,0 --judge-light 0"
  [zdm2-inside]="$zdm2 --eye -300,150,250 --target 100,0,-100 --near 1 --far 2000 --judge-light 0"
  # The eye under two canopies: inside two volumes; nested and overlapping volumes ahead.
  [nested-volumes]="builtin:nested-volumes"
  # The eye 0.19 outside the volume of the high canopy (and of the low one), its near plane
  # (0.5 ahead) inside it.
  [near-plane]="builtin:nested-volumes --eye 3.7,1.6,-1 --target -6,0.5,-2 --near 0.5"
  # A single-sided quad facing away from the sun, a fan of three fins on one edge, an open box.
  [open-meshes]="builtin:open-meshes"
)
read -ra scenes <<<"${STUDY_SCENES:-${all_scenes[*]}}"
for scene in "${scenes[@]}"; do
  [[ -n ${view[$scene]:-} ]] || { echo "shadow_volume_study: unknown scene '$scene' (${all_scenes[*]})" >&2; exit 2; }
done
mkdir -p "$out"

# The configurations: a label, the technique's settings, the count a correct
# stencil holds (classify.h: light-facing crossings for per-triangle and
# silhouette volumes, every crossing for the general method; none where
# culling and clamping leave only the lit/shadowed answer exact).
configs=()
for counting in zpass zfail mixed; do
  for volume in triangles silhouette general; do
    count=closed
    [[ $volume == general ]] && count=triangles
    configs+=("$counting-$volume|counting=$counting volume=$volume|$count")
  done
done
configs+=("zpass-general-uncorrected|counting=zpass volume=general eye_correction=0|triangles")
configs+=("zfail-general-add_k|counting=zfail volume=general multiplicity=add_k|triangles")
catalogue=$("$shadowlab" techniques)
has_parameter() {  # key
  awk -v k="--set $1=" '/^[^ ]/ { on = ($0 == "shadow-volume") } on && index($0, k) { found = 1 } END { exit !found }' \
    <<<"$catalogue"
}
if has_parameter cull && has_parameter clamp; then
  for counting in zpass zfail; do
    configs+=("$counting-general-cull|counting=$counting volume=general cull=1|none")
    configs+=("$counting-general-clamp|counting=$counting volume=general clamp=1|none")
    configs+=("$counting-general-cull-clamp|counting=$counting volume=general cull=1 clamp=1|none")
  done
fi

links=()
summary="$out/summary.txt"
printf 'shadow-volume study, %s x %s\n' "$width" "$height" >"$summary"
for scene in "${scenes[@]}"; do
  read -ra flags <<<"${view[$scene]}"
  flags+=(--width "$width" --height "$height")
  printf '\n== %s: %s\n' "$scene" "${view[$scene]}" >>"$summary"
  printf '%-30s %8s %9s %12s %9s %12s\n' configuration judged "false %" "count errors" "at edges" "fill per px" \
    >>"$summary"
  for config in "${configs[@]}"; do
    IFS='|' read -r label settings count <<<"$config"
    sets=()
    for setting in $settings; do sets+=(--set "$setting"); done
    report="$scene-$label"
    "$shadowlab" diff "${flags[@]}" --technique shadow-volume "${sets[@]}" --stencil-count "$count" \
      --fail-percent 100 --report "$out/$report" >/dev/null 2>"$out/.stderr" \
      || { cat "$out/.stderr" >&2; exit 1; }
    metrics="$out/$report/metrics.json"
    errors=$(study_figure "$metrics" count_errors)
    at_edges=$(study_figure "$metrics" count_errors_at_edges)
    [[ $count == none ]] && errors="-" && at_edges="-"
    printf '%-30s %8s %9.3f %12s %9s %12.2f\n' "$label" "$(study_figure "$metrics" counted)" \
      "$(study_figure "$metrics" false_percent)" "$errors" "$at_edges" "$(study_figure "$metrics" per_pixel)" >>"$summary"
    links+=("$report|$scene: $settings")
  done
done
rm -f "$out/.stderr"

study_index "$out" "shadow-volume study ($width x $height)" "$summary" "${links[@]}"
cat "$summary"
echo "open $out/index.html"
