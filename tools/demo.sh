#!/usr/bin/env bash
# The main job: set up, build, render the built-in default scene with every
# technique into out/ (PNG images and EXR AOVs), then judge planar-shadow
# against the Embree ground truth and write the diff report (a web page).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
mkdir -p out
for technique in unshadowed planar-shadow shadow-map; do
  build/tools/shadowlab render --technique "$technique" --width 1280 --height 720 \
    --out "out/default-$technique.png" \
    --aov "depth=out/default-$technique-depth.exr,stencil=out/default-$technique-stencil.png,shadow=out/default-$technique-shadow.exr"
  echo "wrote out/default-$technique.png"
done
build/tools/shadowlab diff --technique planar-shadow --width 1280 --height 720 --report out/report-planar-shadow
echo "open out/report-planar-shadow/index.html in a browser"
