#!/usr/bin/env bash
# Issue 8's side-by-side benchmark: shadowlab against Mesa's llvmpipe on the
# passes the shadow algorithms are made of (tools/peer/peer_inputs.h): the
# 2048 x 2048 light depth pass, the 1920 x 1080 camera pass with 2x2 PCF,
# and the z-fail stencil pass of silhouette volumes. For each scene and
# 1 and 2 threads, shadowlab-peer runs both alternately and prints one JSON
# line per workload; they are gathered in OUT_DIR/results.jsonl, and
# OUT_DIR/table.md holds the medians, ratios (llvmpipe / shadowlab), each
# side's 2-thread speedup and the agreement of llvmpipe's buffers with
# shadowlab's, under the CPU and Mesa version it was measured on.
# A benchmark, not a test: the figures are noisy where other work shares the
# machine; run it on a quiet one.
#   usage: tools/llvmpipe_bench.sh [OUT_DIR]   (default out/llvmpipe-bench in the checkout)
# Environment: SHADOWLAB_BUILD (the build folder, default build; configured
# and built here if needed), SHADOWLAB_SHARED (default ../shared),
# BENCH_FRAMES (timed runs per side, default 7), BENCH_THREADS (default "1 2").
set -euo pipefail
[[ $# -le 1 ]] || { echo "usage: llvmpipe_bench.sh [OUT_DIR]" >&2; exit 2; }
out=${1:+$(realpath -m "$1")}  # a given folder is relative to where the script is run
cd "$(dirname "$0")/.."
out=${out:-$PWD/out/llvmpipe-bench}
build=${SHADOWLAB_BUILD:-build}
shared=${SHADOWLAB_SHARED:-../shared}
frames=${BENCH_FRAMES:-7}
read -ra thread_counts <<<"${BENCH_THREADS:-1 2}"
if [[ -d $out && -n $(ls -A "$out") ]]; then
  echo "llvmpipe_bench: $out exists and is not empty; give a new folder" >&2
  exit 2
fi

# Build the peer (configuring first if the build folder is new).
if [[ ! -f $build/CMakeCache.txt ]]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
peer=$build/tools/peer/shadowlab-peer
if ! cmake --build "$build" --target shadowlab-peer shadowlab -j2 >"$build/.llvmpipe_bench_build.log" 2>&1 || [[ ! -x $peer ]]; then
  if ! grep -q '^OPENGL_egl_LIBRARY:FILEPATH=/' "$build/CMakeCache.txt" ||
    ! grep -q '^OPENGL_opengl_LIBRARY:FILEPATH=/' "$build/CMakeCache.txt"; then
    echo "llvmpipe_bench: shadowlab-peer is not built: Mesa's GL and EGL development files are missing" \
      "(apt-get install libegl-dev libopengl-dev libgl1-mesa-dri, then rerun)" >&2
  else
    tail -n 20 "$build/.llvmpipe_bench_build.log" >&2
    echo "llvmpipe_bench: building shadowlab-peer failed" >&2
  fi
  exit 2
fi

# The scenes: a name, then the peer's flags (the zdm2 arena seen from above,
# as the shadow-volume study sees it).
scenes=(
  "boxes|--scene builtin:boxes"
  "zdm2-arena|--scene $shared/scenes/sauerbraten_zdm2/zdm2.glb --eye 0,700,500 --target 0,0,0"
  "metal_rough_spheres|--scene $shared/scenes/metal_rough_spheres/MetalRoughSpheresNoTextures.glb"
)
mkdir -p "$out"
load_before=$(cut -d' ' -f1-3 /proc/loadavg)  # other work on the machine makes the figures noisy
results=$out/results.jsonl
: >"$results"
for entry in "${scenes[@]}"; do
  name=${entry%%|*}
  read -ra flags <<<"${entry#*|}"
  if [[ ${flags[1]} != builtin:* && ! -f ${flags[1]} ]]; then
    echo "llvmpipe_bench: note: skipping $name (${flags[1]} is missing)" >&2
    continue
  fi
  for threads in "${thread_counts[@]}"; do
    echo "llvmpipe_bench: $name, $threads thread(s)" >&2
    "$peer" "${flags[@]}" --threads "$threads" --frames "$frames" --workload all 2>"$out/.stderr" |
      sed "s/^{/{\"name\":\"$name\",/" >>"$results" || { cat "$out/.stderr" >&2; exit 1; }
  done
done
rm -f "$out/.stderr"

# The machine's own 2-thread speedups at the time of the run, the ceilings
# for the passes': compute-bound code (`shadowlab bench --pass compute`) and
# memory-bound (a 4096 x 4096 depth clear, 64 MiB, beyond the caches). On a
# VM whose second vCPU is shared they vary from run to run.
machine=$out/machine.jsonl
: >"$machine"
for pass in compute clear; do
  for threads in 1 2; do
    "$build/tools/shadowlab" bench --pass "$pass" --width 4096 --height 4096 --threads "$threads" --frames 9 \
      2>/dev/null | sed "s/^{/{\"bound\":\"$pass\",/" >>"$machine"
  done
done

# One number or string of a JSON line (flat, as the peer prints it).
field() {  # line key
  local v
  v=$(grep -o "\"$2\":\(\"[^\"]*\"\|[^,}]*\)" <<<"$1" | head -1) || true
  v=${v#*:}
  v=${v#\"}
  echo "${v%\"}"
}

short() { awk -v x="$1" 'BEGIN { printf "%.2g", x }'; }

# The table: a row per scene, workload and thread count; the speedup of
# each side from 1 to 2 threads on the 2-thread rows.
table=$out/table.md
{
  echo "| scene | workload | threads | shadowlab ms | llvmpipe ms | ratio | paired ratio | shadowlab 2t speedup | llvmpipe 2t speedup | agreement |"
  echo "|---|---|---|---:|---:|---:|---:|---:|---:|---|"
  declare -A one_sl one_gl
  while IFS= read -r line; do
    name=$(field "$line" name)
    workload=$(field "$line" workload)
    threads=$(field "$line" threads)
    sl=$(field "$line" shadowlab_ms)
    gl=$(field "$line" llvmpipe_ms)
    key="$name/$workload"
    speed_sl="" speed_gl=""
    if [[ $threads == 1 ]]; then
      one_sl[$key]=$sl one_gl[$key]=$gl
    elif [[ $threads == 2 && -n ${one_sl[$key]:-} ]]; then
      speed_sl=$(awk -v a="${one_sl[$key]}" -v b="$sl" 'BEGIN { printf "%.2f", a / b }')
      speed_gl=$(awk -v a="${one_gl[$key]}" -v b="$gl" 'BEGIN { printf "%.2f", a / b }')
    fi
    agreement="coverage +$(field "$line" coverage_only_shadowlab)/-$(field "$line" coverage_only_llvmpipe)"
    agreement+=", depth $(field "$line" depth_differ) / $(field "$line" depth_differ_1e-4)"
    agreement+=" (max $(short "$(field "$line" depth_max_diff)"))"
    [[ $workload == camera ]] &&
      agreement+=", shade $(field "$line" shade_differ) (max $(short "$(field "$line" shade_max_diff)"))"
    [[ $workload == stencil ]] &&
      agreement+=", stencil $(field "$line" stencil_differ) (nonzero $(field "$line" stencil_nonzero_shadowlab)/$(field "$line" stencil_nonzero_llvmpipe))"
    printf '| %s (%s tris) | %s | %s | %.1f | %.1f | %.2f | %.2f | %s | %s | %s |\n' "$name" "$(field "$line" triangles)" \
      "$workload" "$threads" "$sl" "$gl" "$(field "$line" ratio)" "$(field "$line" paired_ratio)" "$speed_sl" \
      "$speed_gl" "$agreement"
  done <"$results"
  echo
  echo "ratio = llvmpipe ms / shadowlab ms (above 1: shadowlab is faster); medians of $frames alternating runs."
  echo "paired ratio = the median of the ratios of each back-to-back pair of runs (less moved by the machine's"
  echo "slow spells, which slow both runs of a pair)."
  echo "agreement: coverage +N/-M = pixels written by shadowlab only / by llvmpipe only; depth A / B = pixels"
  echo "where both wrote and depths differ by more than 1e-6 / by more than 1e-4 (a different surface); shade ="
  echo "pixels whose Lambert * lit differs by more than 1/256; stencil = pixels whose counts differ (nonzero"
  echo "counts shadowlab/llvmpipe)."
  echo
  # The family and model too: a VM's "AMD EPYC" may be a Zen 4 (family 25) one day and a Zen 5
  # (26) the next, and the ratios move with it.
  echo "CPU: $(lscpu | sed -n 's/^Model name: *//p' | head -1)" \
    "(family $(sed -n 's/^cpu family[[:space:]]*: //p' /proc/cpuinfo | head -1)," \
    "model $(sed -n 's/^model[[:space:]]*: //p' /proc/cpuinfo | head -1)), $(nproc) cores;" \
    "SIMD flags: $(lscpu | sed -n 's/^Flags: *//p' | tr ' ' '\n' | grep -x 'sse4_2\|avx\|avx2\|fma\|avx512[a-z]*' |
      tr '\n' ' ')"
  speedup_of() {  # bound: the 2-thread speedup of the median
    local one two
    one=$(grep "\"bound\":\"$1\"" "$machine" | grep '"threads":1,' | head -1)
    two=$(grep "\"bound\":\"$1\"" "$machine" | grep '"threads":2,' | head -1)
    awk -v a="$(field "$one" median_ms)" -v b="$(field "$two" median_ms)" 'BEGIN { if (b > 0) printf "%.2f", a / b }'
  }
  echo "The machine's own 2-thread speedup at the time: compute-bound $(speedup_of compute)" \
    "(\`shadowlab bench --pass compute\`), memory-bound $(speedup_of clear) (a 4096 x 4096 depth clear)."
  last=$(tail -n1 "$results")
  echo "Mesa: $(field "$last" gl_version | grep -o 'Mesa.*'), renderer $(field "$last" gl_renderer);" \
    "load average before / after: $load_before / $(cut -d' ' -f1-3 /proc/loadavg)"
} >"$table"
cat "$table"
