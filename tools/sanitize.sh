#!/usr/bin/env bash
# Builds everything with AddressSanitizer and UndefinedBehaviorSanitizer in
# build-sanitize/ and runs the test suite there, all but two shell-driven
# tests: the determinism gate (every technique rendered eight times on two
# scenes: over 15 minutes under ASan, and it checks bytes, not memory) and
# hostile_cli (the hostile corpus once more through the command line: 13
# minutes; the corpus itself runs in-process in test_hostile, and the command
# line's paths in cli_end_to_end). Both run in the normal build.
#   usage: tools/sanitize.sh
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh packages
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHADOWLAB_SANITIZE="address;undefined"
cmake --build build-sanitize -j"$jobs"
# Leaks in third-party libraries' static initialisation are not ours to fix;
# real leaks in our code still fail the run (detect_leaks stays on).
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export SHADOWLAB_NO_MEMORY_LIMIT=1  # ASan reserves terabytes of address space
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# peer_depth_smoke runs Mesa's llvmpipe (JIT and driver threads) in the
# process: a second opinion for the benchmark, not code of ours to sanitize.
ctest --test-dir build-sanitize --output-on-failure -j"$jobs" -E '^(determinism_gate|hostile_cli|peer_depth_smoke)$'
