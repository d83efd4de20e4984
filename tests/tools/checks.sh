# Sourced by the end-to-end test scripts: a scratch folder removed on exit,
# and pass/fail counters with one summary line.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
pass() { passed=$((passed + 1)); }
fail() { failed=$((failed + 1)); echo "FAIL: $*"; }
# summary NAME: prints the counts; the script's status is failure if any failed.
summary() {
  echo "$1: $passed passed, $failed failed"
  [[ $failed -eq 0 ]]
}
