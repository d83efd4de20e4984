#!/usr/bin/env bash
# The reflection study: on the mirror scenes (the built-in mirrors scene,
# the built-in closed mirror room, and the zdm2 arena with a mirror floor at
# height 20, its lower parts flooded), the diff report of every reflection
# technique: planar reflection by reflected geometry and by reflected camera
# (depth 1 and 2; shadows from Embree's rays, from a shadow map, from
# planar-shadow), environment-map, and parallax-cube-map (in the room also
# with a box proxy of half the room). Each is judged on every mirror pixel
# against the truth's mirror rays shaded the same way. Writes
# OUT_DIR/index.html linking every report, and OUT_DIR/summary.txt: per
# scene and configuration the mirror pixels judged, the reflection's RMS and
# mean absolute color error (linear), and the share of mirror pixels off by
# more than 0.05.
#   usage: tools/reflection_study.sh [OUT_DIR]   (default out/reflections in the checkout)
# Environment: SHADOWLAB (the binary, default build/tools/shadowlab),
# SHADOWLAB_SHARED (the shared folder, default ../shared), STUDY_WIDTH and
# STUDY_HEIGHT (default 640 x 360), STUDY_SCENES (a subset of: mirrors mirror-room zdm2-floor).
set -euo pipefail
[[ $# -le 1 ]] || { echo "usage: reflection_study.sh [OUT_DIR]" >&2; exit 2; }
out=${1:+$(realpath -m "$1")}  # a given folder is relative to where the script is run
cd "$(dirname "$0")/.."
out=${out:-out/reflections}
shadowlab=${SHADOWLAB:-build/tools/shadowlab}
shared=${SHADOWLAB_SHARED:-../shared}
width=${STUDY_WIDTH:-640}
height=${STUDY_HEIGHT:-360}
[[ -x $shadowlab ]] || { echo "reflection_study: $shadowlab is not built" >&2; exit 2; }
# shellcheck source=tools/study_common.sh
source tools/study_common.sh

# The scenes: the view, and the settings every technique gets there.
zdm2="$shared/scenes/sauerbraten_zdm2/zdm2.glb"
all_scenes=(mirrors mirror-room zdm2-floor)
declare -A view=(
  [mirrors]="builtin:mirrors"
  [mirror-room]="builtin:mirror-room"
  [zdm2-floor]="$zdm2 --eye 0,700,500 --target 0,0,0"
)
declare -A scene_sets=(
  [mirrors]=""
  [mirror-room]=""
  [zdm2-floor]="mirror_floor=20"
)
# Configurations one scene adds: in the closed room, a box proxy of half
# the room, outside which the parallax correction falls back to the plain
# direction.
declare -A scene_configs=(
  [mirror-room]="parallax-cube-map-half-box|parallax-cube-map|shadows=raytraced-shadow box=-5,0,-5,5,4,0"
)
read -ra scenes <<<"${STUDY_SCENES:-${all_scenes[*]}}"
for scene in "${scenes[@]}"; do
  [[ -n ${view[$scene]:-} ]] || { echo "reflection_study: unknown scene '$scene' (${all_scenes[*]})" >&2; exit 2; }
done
mkdir -p "$out"

# The configurations: a label, the technique, its settings.
configs=(
  "planar-geometry|planar-reflection|method=geometry shadows=raytraced-shadow"
  "planar-camera|planar-reflection|method=camera shadows=raytraced-shadow"
  "planar-geometry-depth2|planar-reflection|method=geometry depth=2 shadows=raytraced-shadow"
  "planar-camera-depth2|planar-reflection|method=camera depth=2 shadows=raytraced-shadow"
  "planar-geometry-shadow-map|planar-reflection|method=geometry shadows=shadow-map"
  "planar-camera-planar-shadow|planar-reflection|method=camera shadows=planar-shadow"
  "environment-map|environment-map|shadows=raytraced-shadow"
  "parallax-cube-map|parallax-cube-map|shadows=raytraced-shadow"
)

links=()
summary="$out/summary.txt"
printf 'reflection study, %s x %s\n' "$width" "$height" >"$summary"
for scene in "${scenes[@]}"; do
  read -ra flags <<<"${view[$scene]}"
  flags+=(--width "$width" --height "$height")
  printf '\n== %s: %s %s\n' "$scene" "${view[$scene]}" "${scene_sets[$scene]}" >>"$summary"
  printf '%-30s %13s %10s %10s %12s\n' configuration "mirror pixels" RMS MAE "off > 0.05 %" >>"$summary"
  here=("${configs[@]}")
  [[ -n ${scene_configs[$scene]:-} ]] && here+=("${scene_configs[$scene]}")
  for config in "${here[@]}"; do
    IFS='|' read -r label technique settings <<<"$config"
    sets=()
    for setting in $settings ${scene_sets[$scene]}; do sets+=(--set "$setting"); done
    report="$scene-$label"
    "$shadowlab" diff "${flags[@]}" --technique "$technique" "${sets[@]}" --fail-percent 100 \
      --report "$out/$report" >/dev/null 2>"$out/.stderr" || { cat "$out/.stderr" >&2; exit 1; }
    metrics="$out/$report/metrics.json"
    printf '%-30s %13s %10.5f %10.6f %12.3f\n' "$label" "$(study_figure "$metrics" mirror_pixels)" \
      "$(study_figure "$metrics" rms)" "$(study_figure "$metrics" mae)" \
      "$(study_figure "$metrics" over_threshold_percent)" >>"$summary"
    links+=("$report|$scene: $technique $settings ${scene_sets[$scene]}")
  done
done
rm -f "$out/.stderr"
study_index "$out" "reflection study ($width x $height)" "$summary" "${links[@]}"
cat "$summary"
echo "open $out/index.html"
