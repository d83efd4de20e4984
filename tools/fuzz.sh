#!/usr/bin/env bash
# Builds the libFuzzer targets with clang, ASan and UBSan in build-fuzz/ and
# runs each for SECONDS (default 60), seeded with tests/fuzz/seeds, the shared
# scenes and the glTF-Validator corpus. A crash leaves its input in build-fuzz/ and fails.
#   usage: tools/fuzz.sh [SECONDS]
# SHADOWLAB_FUZZ_SEED fixes libFuzzer's random seed (CI uses 1, so a run
# explores the same inputs each time); unset, every run differs.
# SHADOWLAB_FUZZ_RUNS stops each target after that many inputs (SECONDS
# stays the upper bound), so a CI run does the same work on any machine.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shared=${SHADOWLAB_SHARED:-../shared}
SHADOWLAB_FUZZ=1 tools/setup.sh packages
command -v clang++ >/dev/null || { echo "fuzz: clang++ is missing" >&2; exit 2; }
jobs=$(nproc 2>/dev/null || echo 2)
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHADOWLAB_TESTS=OFF \
  -DSHADOWLAB_FUZZ=ON -DSHADOWLAB_SANITIZE="address;undefined;fuzzer-no-link" >/dev/null
cmake --build build-fuzz -j"$jobs" --target fuzz_gltf fuzz_raster

# Seeds: the first byte chooses the parser (odd: .glb, even: .gltf).
corpus=build-fuzz/corpus
mkdir -p "$corpus/gltf" "$corpus/raster"
cp tests/fuzz/seeds/gltf/* "$corpus/gltf/"
cp tests/fuzz/seeds/raster/* "$corpus/raster/"
if [[ -d $shared ]]; then
  n=0
  while IFS= read -r -d '' f; do
    [[ $(stat -c %s "$f") -lt 300000 ]] || continue
    case $f in *.glb) prefix='\001' ;; *) prefix='\000' ;; esac
    { printf "$prefix"; cat "$f"; } >"$corpus/gltf/seed-$n"
    n=$((n + 1))
  done < <(find "$shared/scenes" "$shared/gltf-validator-corpus" \( -name '*.glb' -o -name '*.gltf' \) -print0 | sort -z)
fi

cd build-fuzz
runs=()
[[ -n ${SHADOWLAB_FUZZ_RUNS:-} ]] && runs=(-runs="$SHADOWLAB_FUZZ_RUNS")
export ASAN_OPTIONS=detect_leaks=0
./tests/fuzz/fuzz_gltf -seed="${SHADOWLAB_FUZZ_SEED:-0}" -max_total_time="$seconds" "${runs[@]}" -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 corpus/gltf
./tests/fuzz/fuzz_raster -seed="${SHADOWLAB_FUZZ_SEED:-0}" -max_total_time="$seconds" "${runs[@]}" -timeout=10 -rss_limit_mb=4096 -print_final_stats=1 corpus/raster
