#!/usr/bin/env bash
# shadowlab-peer on the small default scene, depth workload, one frame: it
# must exit 0 and print a JSON line in which llvmpipe's coverage of the map
# differs from shadowlab's by at most MAX_PIXELS pixels each way (both use 8
# sub-pixel bits and the top-left rule; measured 1 and 1: a texel centre on
# an edge, where the two snap a vertex to a different 1/256).
#   usage: peer_smoke.sh PEER
set -euo pipefail
peer=$1
max_pixels=4
line=$("$peer" --workload depth --scene builtin:default --frames 1 --threads 1)
for key in coverage_only_shadowlab coverage_only_llvmpipe; do
  value=$(grep -o "\"$key\":[0-9]*" <<<"$line" | cut -d: -f2)
  [[ -n $value ]] || { echo "peer_smoke: no $key in: $line" >&2; exit 1; }
  ((value <= max_pixels)) || { echo "peer_smoke: $key = $value > $max_pixels: $line" >&2; exit 1; }
done
echo "$line"
