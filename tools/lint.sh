#!/usr/bin/env bash
# clang-tidy with the checks in .clang-tidy over every source file of the
# project (not the tests), using build/compile_commands.json. Any warning
# fails.
#   usage: tools/lint.sh
set -euo pipefail
cd "$(dirname "$0")/.."
SHADOWLAB_LINT=1 tools/setup.sh packages
[[ -f build/compile_commands.json ]] || tools/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
# Only the files this build compiles: tools/peer is built only where Mesa's
# GL and EGL development files are installed.
mapfile -t sources < <(git ls-files 'raster/*.cpp' 'pipeline/*.cpp' 'techniques/*.cpp' 'tools/*.cpp' |
  while read -r file; do grep -qF "/$file\"" build/compile_commands.json && echo "$file"; done)
run-clang-tidy -quiet -p build -j "$jobs" "${sources[@]}" 2>&1 | grep -v '^[0-9]* warnings generated' >build/lint.log || true
if grep -qE 'warning:|error:' build/lint.log; then
  grep -E -A3 'warning:|error:' build/lint.log
  echo "lint: clang-tidy found problems (build/lint.log)" >&2
  exit 1
fi
echo "lint: ${#sources[@]} files clean"
