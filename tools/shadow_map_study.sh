#!/usr/bin/env bash
# The shadow-map study: on the default scene and on the zdm2 arena, judged
# for the sun, the compare page of every shadow-map technique, then for each
# technique a sweep of constant_bias and of slope_bias (each with the other
# biases, and offset_units, at 0) and one of the map size from 512 to 8192
# (at the default biases), each only where the technique has the parameter. Writes OUT_DIR/index.html
# linking every report and OUT_DIR/summary.txt (the best point of each sweep,
# the false percentage at each size).
#   usage: tools/shadow_map_study.sh [OUT_DIR]   (default out/shadow-maps in the checkout)
# Environment: SHADOWLAB (the binary, default build/tools/shadowlab),
# SHADOWLAB_SHARED (the shared folder, default ../shared), STUDY_WIDTH and
# STUDY_HEIGHT (default 640 x 360), STUDY_STEPS (sweep points, default 11),
# STUDY_SIZES (default "512 1024 2048 4096 8192"): smaller values for a quick run.
set -euo pipefail
[[ $# -le 1 ]] || { echo "usage: shadow_map_study.sh [OUT_DIR]" >&2; exit 2; }
out=${1:+$(realpath -m "$1")}  # a given folder is relative to where the script is run
cd "$(dirname "$0")/.."
out=${out:-out/shadow-maps}
shadowlab=${SHADOWLAB:-build/tools/shadowlab}
shared=${SHADOWLAB_SHARED:-../shared}
width=${STUDY_WIDTH:-640}
height=${STUDY_HEIGHT:-360}
steps=${STUDY_STEPS:-11}
sizes=${STUDY_SIZES:-512 1024 2048 4096 8192}
[[ -x $shadowlab ]] || { echo "shadow_map_study: $shadowlab is not built" >&2; exit 2; }
mkdir -p "$out"

# The scenes: name, then the view and judged light (the sun: the default
# scene's second light, the arena's first), then the constant_bias range in
# world units (the arena is about a hundred times larger).
scenes=(default zdm2)
declare -A view=(
  [default]="--judge-light 1"
  [zdm2]="$shared/scenes/sauerbraten_zdm2/zdm2.glb --eye 0,700,500 --target 0,0,0 --judge-light 0"
)
declare -A constant_range=([default]="0:0.1" [zdm2]="0:10")
slope_range="0:6"

# Every technique of the compare page (its default list) and its parameters,
# read from `shadowlab techniques`.
catalogue=$("$shadowlab" techniques)
mapfile -t techniques < <(grep -E '^(pcf|raytraced-shadow|[a-z-]*shadow-map)$' <<<"$catalogue")
has_parameter() {  # technique key
  awk -v t="$1" -v k="--set $2=" '/^[^ ]/ { on = ($0 == t) } on && index($0, k) { found = 1 } END { exit !found }' \
    <<<"$catalogue"
}

# Sets `accepted` to the sizes of STUDY_SIZES a technique takes
# (cube-shadow-map's six faces stop at 4096): each tried once on a tiny frame
# of the default scene, a refusal noted in the summary.
declare -A accepted_cache=()
accepted_sizes() {  # technique
  if [[ -z ${accepted_cache[$1]:-} ]]; then
    local list="" size
    for size in $sizes; do
      if "$shadowlab" render --technique "$1" --set "size=$size" --width 8 --height 8 --out "$out/.probe.png" \
        >/dev/null 2>&1; then
        list+="$size "
      else
        printf '%-26s size %s refused\n' "$1" "$size" >>"$summary"
      fi
    done
    rm -f "$out/.probe.png"
    accepted_cache[$1]=$list
  fi
  read -ra accepted <<<"${accepted_cache[$1]}"
}

links=()
summary="$out/summary.txt"
printf 'shadow-map study, %s x %s, judged for the sun\n' "$width" "$height" >"$summary"
for scene in "${scenes[@]}"; do
  read -ra flags <<<"${view[$scene]}"
  flags+=(--width "$width" --height "$height")
  printf '\n== %s\n' "$scene" >>"$summary"

  # Step 1: every technique side by side.
  "$shadowlab" compare "${flags[@]}" --report "$out/$scene-compare" >/dev/null
  links+=("$scene-compare|$scene: every shadow-map technique compared")

  for technique in "${techniques[@]}"; do
    # Step 2: the bias sweeps, each from 0 (no bias).
    for key in constant_bias slope_bias; do
      has_parameter "$technique" "$key" || continue
      range=${constant_range[$scene]}
      [[ $key == slope_bias ]] && range=$slope_range
      # The other biases at 0, so that the sweep shows this one alone.
      others=()
      for other in constant_bias slope_bias offset_units; do
        [[ $other != "$key" ]] && has_parameter "$technique" "$other" && others+=(--set "$other=0")
      done
      report="$scene-$technique-$key"
      line=$("$shadowlab" sweep "${flags[@]}" --technique "$technique" "${others[@]}" --param "$key=$range:$steps" \
        --quiet --report "$out/$report")
      best=$(sed -n 's/.*(least total error at \(.*\))$/\1/p' <<<"$line")
      false_total=$(sed -n '/"best": {/,$p' "$out/$report/sweep.json" | grep -o '"false_total": [0-9]*' | grep -o '[0-9]*$')
      printf '%-26s %-14s sweep %-10s best %s: %s false pixels\n' "$technique" "$key" "$range" "$best" \
        "$false_total" >>"$summary"
      links+=("$report|$scene: $technique over $key $range")
    done

    # Step 3: one sweep over the map sizes (a value list: powers of two), of
    # the sizes the technique takes.
    has_parameter "$technique" size || continue
    accepted_sizes "$technique"
    (( ${#accepted[@]} >= 2 )) || continue
    report="$scene-$technique-size"
    "$shadowlab" sweep "${flags[@]}" --technique "$technique" --param "size=$(IFS=,; echo "${accepted[*]}")" \
      --quiet --report "$out/$report" >/dev/null
    # sweep.csv: the size first, false_percent the 13th column.
    figures=$(awk -F, 'NR > 1 { printf " %s:%.3f%%", $1, $13 }' "$out/$report/sweep.csv")
    printf '%-26s %-14s false at size%s\n' "$technique" size "$figures" >>"$summary"
    links+=("$report|$scene: $technique over map size ${accepted[*]}")
  done
done

# Step 4: the index, written last.
{
  printf '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n<title>shadow-map study</title>\n'
  printf '</head>\n<body>\n<h1>shadow-map study (%s x %s, the sun)</h1>\n<ul>\n' "$width" "$height"
  for link in "${links[@]}"; do printf '<li><a href="%s/index.html">%s</a></li>\n' "${link%%|*}" "${link#*|}"; done
  printf '</ul>\n<h2>Summary</h2>\n<pre>\n'
  sed 's/&/\&amp;/g; s/</\&lt;/g; s/>/\&gt;/g' "$summary"
  printf '</pre>\n</body>\n</html>\n'
} >"$out/index.html"
cat "$summary"
echo "open $out/index.html"
