#!/usr/bin/env bash
# A diff page and a sweep page opened in headless chromium (tools/check_report.sh):
# both must load with no console error.
#   usage: browser_test.sh SHADOWLAB CHECK_REPORT
set -euo pipefail
shadowlab=$1
check=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$shadowlab" diff --technique planar-shadow --width 240 --height 135 --report "$work/diff" >/dev/null
"$shadowlab" sweep --technique planar-shadow --param offset_units=-8:0:3 --width 160 --height 90 --quiet \
  --report "$work/sweep" >/dev/null
"$check" "$work/diff" "$work/diff.png"
"$check" "$work/sweep" "$work/sweep.png"
