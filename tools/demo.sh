#!/usr/bin/env bash
# The main job: set up, build, and render the built-in default scene with
# every technique of the foundation, into out/ (PNG images and EXR AOVs).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
mkdir -p out
for technique in unshadowed planar-shadow; do
  build/tools/shadowlab render --technique "$technique" --width 1280 --height 720 \
    --out "out/default-$technique.png" \
    --aov "depth=out/default-$technique-depth.exr,stencil=out/default-$technique-stencil.png,shadow=out/default-$technique-shadow.exr"
  echo "wrote out/default-$technique.png"
done
