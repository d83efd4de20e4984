#!/usr/bin/env bash
# Opens a shadowlab report in Debian's headless chromium, saves a screenshot
# and fails on any console message the page did not mean to write.
#   usage: tools/check_report.sh DIR [SCREENSHOT.png]
# DIR holds index.html (from `shadowlab diff` or `shadowlab sweep`). The page
# logs "shadowlab report: ok: ..." once its images decoded (and its chart was
# drawn); chromium prints every console message, whatever its level, as an
# INFO:CONSOLE line on stderr, so any other CONSOLE line (an uncaught
# exception, a resource that failed to load, an error the page logged) fails.
# Exit 0 when the page is clean, 1 when it is not, 2 on bad usage.
set -uo pipefail

if [[ $# -lt 1 || $# -gt 2 || ! -f $1/index.html ]]; then
  echo "usage: check_report.sh DIR [SCREENSHOT.png] (DIR/index.html must exist)" >&2
  exit 2
fi
browser=$(command -v chromium || command -v chromium-browser || true)
if [[ -z $browser ]]; then
  echo "check_report: chromium not found (apt-get install chromium, or SHADOWLAB_BROWSER=1 tools/setup.sh)" >&2
  exit 2
fi
page=$(realpath "$1/index.html")
shot=${2:-$1/screenshot.png}
profile=$(mktemp -d)
log=$(mktemp)
trap 'rm -rf "$profile" "$log"' EXIT

timeout 120 "$browser" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync --user-data-dir="$profile" \
  --screenshot="$shot" --window-size=1280,2000 --enable-logging=stderr --v=0 "file://$page" >/dev/null 2>"$log"
status=$?
if [[ $status -ne 0 ]]; then
  echo "check_report: chromium exited with status $status" >&2
  grep -v dbus "$log" | tail -5 >&2
  exit 1
fi
[[ -s $shot ]] || { echo "check_report: no screenshot written" >&2; exit 1; }

console=$(grep -E ':CONSOLE(:|\()' "$log" || true)
unexpected=$(grep -v '"shadowlab report: ok: ' <<<"$console" | grep -v '^$' || true)
if [[ -n $unexpected ]]; then
  echo "check_report: console errors in $page:" >&2
  echo "$unexpected" >&2
  exit 1
fi
if ! grep -q '"shadowlab report: ok: ' <<<"$console"; then
  echo "check_report: the page never reported that it loaded (scripts blocked or not run?)" >&2
  exit 1
fi
echo "check_report: $page is clean; screenshot $shot"
