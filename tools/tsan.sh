#!/usr/bin/env bash
# Builds the rasterizer and technique tests with ThreadSanitizer in
# build-tsan/ and runs the threaded ones: the raster suite (its determinism
# tests draw with 1 to 8 workers) and every technique test.
#   usage: tools/tsan.sh
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh packages
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHADOWLAB_SANITIZE=thread >/dev/null
cmake --build build-tsan -j"$jobs" --target test_raster test_techniques
# Our threads are raster/worker_pool.h's, whose hand-offs TSan sees; the
# suppressions cover Embree's own threads only (see the file).
export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tools/tsan.supp}
build-tsan/tests/raster/test_raster
build-tsan/tests/techniques/test_techniques
