#!/usr/bin/env bash
# Cost against work (issue 8): the depth-only pass timed by `shadowlab bench`
#   - against the triangle count: the procedural box field builtin:boxes:N
#     (closed boxes, N from 10k to 4M triangles) at 2048 x 2048;
#   - against the target size: builtin:boxes (250k triangles) at 512^2 to
#     8192^2, each beside a depth clear of the same size (`--pass clear`),
#     which writes 4 bytes a pixel and nothing else: the memory bound;
# with 1 and 2 threads. Writes OUT_DIR/results.jsonl (bench's JSON lines, each
# with its sweep), OUT_DIR/table.md (medians, triangles per second, depth
# tests per second, clear bandwidth, 2-thread speedup), OUT_DIR/scaling.svg
# (both sweeps, log-log) and OUT_DIR/plot.txt (the same as text bars). Refuses an OUT_DIR that exists and is not empty.
#   usage: tools/scaling_study.sh [OUT_DIR]   (default out/scaling in the checkout)
# Environment: SHADOWLAB (the binary, default build/tools/shadowlab),
# SCALING_FRAMES (timed frames per run, default 5), SCALING_REPEATS (runs per
# point, the lowest median kept, default 3), SCALING_TRIANGLES and
# SCALING_SIZES (space-separated lists replacing the defaults below).
set -euo pipefail
[[ $# -le 1 ]] || { echo "usage: scaling_study.sh [OUT_DIR]" >&2; exit 2; }
out=${1:+$(realpath -m "$1")}  # a given folder is relative to where the script is run
cd "$(dirname "$0")/.."
out=${out:-out/scaling}
shadowlab=${SHADOWLAB:-build/tools/shadowlab}
frames=${SCALING_FRAMES:-5}
repeats=${SCALING_REPEATS:-3}
read -ra triangle_counts <<<"${SCALING_TRIANGLES:-10000 40000 250000 1000000 4000000}"
read -ra sizes <<<"${SCALING_SIZES:-512 1024 2048 4096 8192}"
[[ -x $shadowlab ]] || { echo "scaling_study: $shadowlab is not built" >&2; exit 2; }
if [[ -e $out && -n $(ls -A "$out" 2>/dev/null) ]]; then
  echo "scaling_study: $out exists and is not empty (give another OUT_DIR)" >&2
  exit 2
fi
mkdir -p "$out"
results="$out/results.jsonl"
: >"$results"

# Bench runs of one point, the line with the lowest median kept (this kind
# of shared VM slows whole runs at random), tagged with its sweep.
measure() {  # sweep threads bench-arguments...
  local sweep=$1 threads=$2
  shift 2
  local line best="" best_ms=""
  for ((run = 0; run < repeats; ++run)); do
    line=$("$shadowlab" bench "$@" --threads "$threads" --frames "$frames" 2>/dev/null | head -1)
    [[ $line == \{* ]] || { echo "scaling_study: bench $* failed" >&2; exit 1; }
    local ms=${line#*\"median_ms\":}
    ms=${ms%%,*}
    if [[ -z $best ]] || awk -v a="$ms" -v b="$best_ms" 'BEGIN { exit !(a < b) }'; then
      best=$line
      best_ms=$ms
    fi
  done
  echo "{\"sweep\":\"$sweep\",${best#\{}" >>"$results"
}

for threads in 1 2; do
  for n in "${triangle_counts[@]}"; do
    echo "scaling_study: $n triangles, $threads thread(s)" >&2
    measure triangles "$threads" "builtin:boxes:$n" --pass depth --width 2048 --height 2048
  done
  for size in "${sizes[@]}"; do
    echo "scaling_study: ${size}x$size, $threads thread(s)" >&2
    measure size "$threads" builtin:boxes --pass depth --width "$size" --height "$size"
    measure clear "$threads" builtin:boxes --pass clear --width "$size" --height "$size"
  done
done

# The JSON lines as tab-separated fields (bench prints flat objects).
fields() {  # key...
  awk -v keys="$*" 'BEGIN { n = split(keys, k, " ") }
    { line = ""
      for (i = 1; i <= n; ++i) {
        v = ""
        if (match($0, "\"" k[i] "\":(\"[^\"]*\"|[^,}]*)")) {
          v = substr($0, RSTART + length(k[i]) + 3, RLENGTH - length(k[i]) - 3); gsub(/"/, "", v)
        }
        line = line (i > 1 ? "\t" : "") v
      }
      print line }' "$results"
}
fields sweep threads triangles width median_ms fragments_covered >"$out/fields.tsv"

cpu=$(lscpu | sed -n 's/^Model name: *//p' | head -1)
simd=$(grep -o -w -E 'avx2|avx512f|fma' /proc/cpuinfo | sort -u | tr '\n' ' ')
awk -F'\t' -v cpu="$cpu" -v simd="$simd" -v frames="$frames" -v repeats="$repeats" '
  { key = $1 "|" $3 "|" $4; ms[key "|" $2] = $5; frag[key] = $6; tri[key] = $3; size[key] = $4
    if (!(key in seen)) { seen[key] = 1; order[++n] = key } }
  END {
    print "| sweep | triangles | target | 1 thread | 2 threads | speedup | triangles/s (2 threads) | depth tests/s (2 threads) | clear GB/s (2 threads) |"
    print "|---|---:|---:|---:|---:|---:|---:|---:|---:|"
    for (i = 1; i <= n; ++i) {
      k = order[i]; split(k, p, "|"); one = ms[k "|1"]; two = ms[k "|2"]
      rate = p[1] == "clear" ? "" : sprintf("%.1f M", tri[k] / two / 1e3)
      tests = p[1] == "clear" ? "" : sprintf("%.0f M", frag[k] / two / 1e3)
      bw = p[1] == "clear" ? sprintf("%.1f", 4 * size[k] * size[k] / two / 1e6) : ""
      printf "| %s | %d | %dx%d | %.1f ms | %.1f ms | %.2f | %s | %s | %s |\n", p[1], tri[k], size[k], size[k], one, two, one / two, rate, tests, bw
    }
    print ""
    print "The lowest of " repeats " medians of " frames " frames (`shadowlab bench --pass depth|clear`); depth tests = pixel centres covered per frame."
    print "CPU: " cpu "; SIMD: " simd
  }' "$out/fields.tsv" >"$out/table.md"

# The plot: time per pass against triangles (left) and target pixels (right),
# log-log, one line per thread count (and the clear beside the depth pass).
awk -F'\t' '
  function px(v, lo, hi, x0, w) { return x0 + w * (log(v) - log(lo)) / (log(hi) - log(lo)) }
  function py(v) { return 40 + 300 * (log(tmax) - log(v)) / (log(tmax) - log(tmin)) }
  { if ($5 <= 0) $5 = 0.001  # a clear too short for the clock
    n++; sw[n] = $1; th[n] = $2; tr[n] = $3; sz[n] = $4 * $4; ms[n] = $5
    if (tmin == "" || $5 < tmin) tmin = $5; if ($5 > tmax) tmax = $5
    if ($1 == "triangles") { if (trmin == "" || $3 < trmin) trmin = $3; if ($3 > trmax) trmax = $3 }
    else { if (szmin == "" || sz[n] < szmin) szmin = sz[n]; if (sz[n] > szmax) szmax = sz[n] } }
  END {
    tmin /= 1.5; tmax *= 1.5
    print "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"900\" height=\"400\" font-family=\"sans-serif\" font-size=\"12\">"
    print "<rect width=\"900\" height=\"400\" fill=\"white\"/>"
    split("triangles size", panel, " ")
    for (q = 1; q <= 2; ++q) {
      x0 = q == 1 ? 60 : 510; lo = q == 1 ? trmin : szmin; hi = q == 1 ? trmax : szmax
      printf "<rect x=\"%d\" y=\"40\" width=\"360\" height=\"300\" fill=\"none\" stroke=\"#888\"/>\n", x0
      printf "<text x=\"%d\" y=\"370\">%s</text>\n", x0 + 100, (q == 1 ? "triangles (depth pass at 2048x2048)" : "target pixels (250k triangles)")
      for (m = 1; m <= n; ++m) if ((q == 1 && sw[m] == "triangles") || (q == 2 && sw[m] != "triangles")) {
        v = q == 1 ? tr[m] : sz[m]; x = px(v, lo, hi, x0, 360)
        printf "<text x=\"%.0f\" y=\"355\" text-anchor=\"middle\" font-size=\"10\">%s</text>\n", x, (v >= 1e6 ? sprintf("%gM", v / 1e6) : sprintf("%gk", v / 1e3))
      }
      split("1 2", threads, " ")
      for (t = 1; t <= 2; ++t) for (c = 1; c <= 2; ++c) {
        want = q == 1 ? "triangles" : (c == 1 ? "size" : "clear")
        if (q == 1 && c == 2) continue
        color = t == 1 ? (c == 1 ? "#c33" : "#c9a") : (c == 1 ? "#36c" : "#9ac")
        path = ""
        for (m = 1; m <= n; ++m) if (sw[m] == want && th[m] == threads[t]) {
          v = q == 1 ? tr[m] : sz[m]
          path = path sprintf("%s%.1f,%.1f ", path == "" ? "M" : "L", px(v, lo, hi, x0, 360), py(ms[m]))
        }
        if (path != "") printf "<path d=\"%s\" fill=\"none\" stroke=\"%s\" stroke-width=\"2\"/>\n", path, color
      }
    }
    for (v = 1; v <= tmax; v *= 10) if (v >= tmin) {
      printf "<text x=\"55\" y=\"%.0f\" text-anchor=\"end\" font-size=\"10\">%g ms</text>\n", py(v) + 4, v
      printf "<line x1=\"60\" x2=\"420\" y1=\"%.0f\" y2=\"%.0f\" stroke=\"#eee\"/>\n", py(v), py(v)
      printf "<line x1=\"510\" x2=\"870\" y1=\"%.0f\" y2=\"%.0f\" stroke=\"#eee\"/>\n", py(v), py(v)
    }
    print "<text x=\"60\" y=\"25\">time per pass (log-log): red 1 thread, blue 2 threads; pale: a depth clear of the same target</text>"
    print "</svg>"
  }' "$out/fields.tsv" >"$out/scaling.svg"
# The same as text (README): one bar per pass, its length the time on a log
# scale from 0.1 ms to 10 s, 1 thread above 2 threads.
awk -F'\t' '
  function bar(v,   k, b) { k = int(12 * (log(v < 0.1 ? 0.1 : v) / log(10) + 1) + 0.5); b = ""; while (k-- > 0) b = b "#"; return b }
  { key = $1 "|" $3 "|" $4; ms[key "|" $2] = $5; if (!(key in seen)) { seen[key] = 1; order[++n] = key } }
  END {
    print "time per pass, log scale: each 12 # are 10 times longer (0.1 ms at the left)"
    for (i = 1; i <= n; ++i) {
      split(order[i], p, "|")
      label = p[1] == "triangles" ? sprintf("%9d triangles", p[2]) : sprintf("%-5s %5dx%-5d", p[1], p[3], p[3])
      printf "%-20s 1 thread  %8.1f ms %s\n", label, ms[order[i] "|1"], bar(ms[order[i] "|1"])
      printf "%-20s 2 threads %8.1f ms %s\n", "", ms[order[i] "|2"], bar(ms[order[i] "|2"])
    }
  }' "$out/fields.tsv" >"$out/plot.txt"
rm "$out/fields.tsv"
cat "$out/table.md"
echo "scaling_study: wrote $out/table.md, $out/scaling.svg and $out/plot.txt" >&2
