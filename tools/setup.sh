#!/usr/bin/env bash
# Installs what a fresh Debian 12 machine is missing (only what is missing,
# so a second run does nothing), then configures and builds shadowlab in
# build/ (Release). Used by tools/demo.sh, tools/test.sh and .ci/run.
#   usage: tools/setup.sh [packages]   (packages: install only, build nothing)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config
  libembree-dev libglm-dev libtinygltf-dev libopenimageio-dev openimageio-tools
  libcli11-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libjs-chart.js
)
# Debian's chromium (large) for tools/check_report.sh, the headless-browser
# check of report pages: only on request, so that CI stays fast.
if [[ ${SHADOWLAB_BROWSER:-0} == 1 ]]; then packages+=(chromium); fi
# clang and its libFuzzer runtime for tools/fuzz.sh, on request too.
if [[ ${SHADOWLAB_FUZZ:-0} == 1 ]]; then packages+=(clang libclang-rt-14-dev); fi
# clang-tidy (with run-clang-tidy) for tools/lint.sh.
if [[ ${SHADOWLAB_LINT:-0} == 1 ]]; then packages+=(clang-tidy); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# "tools/setup.sh packages" stops here (the sanitizer and fuzzing scripts
# build in folders of their own).
[[ ${1:-} == packages ]] && exit 0

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"
