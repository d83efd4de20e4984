#!/usr/bin/env bash
# The hostile-input corpus through every subcommand of the shadowlab command:
# each malformed file gives exit status 2, one line on stderr naming the
# problem, and writes nothing; each hostile geometry renders with every
# technique. Runs each command with a time limit, so a hang fails.
#   usage: hostile_cli_test.sh SHADOWLAB MAKE_HOSTILE_CORPUS
set -uo pipefail
# shellcheck source=/dev/null
source "$(dirname "$0")/../tools/checks.sh"
shadowlab=$1
maker=$2
corpus=$work/corpus
"$maker" "$corpus" || { echo "FAIL: could not write the corpus"; exit 1; }

# run ARGS...: the command with a time limit and 4 GiB of address space
# (not under AddressSanitizer, which reserves far more: tools/sanitize.sh
# sets SHADOWLAB_NO_MEMORY_LIMIT).
limit=4194304
[[ -n ${SHADOWLAB_NO_MEMORY_LIMIT:-} ]] && limit=unlimited
run() { (ulimit -v "$limit"; timeout 60 "$shadowlab" "$@") >"$work/stdout" 2>"$work/stderr" </dev/null; }

techniques=$("$shadowlab" techniques | grep -oE '^[a-z][a-z0-9-]*' | sort -u)
[[ -n $techniques ]] || { echo "FAIL: no techniques listed"; exit 1; }

while IFS=$'\t' read -r name file kind expect canary; do
  scene=$corpus/$file
  out=$work/out
  if [[ $kind == refused ]]; then
    # Every subcommand that reads a scene refuses it the same way.
    for command in "render --out $out.png" "truth --out $out" "diff --technique unshadowed --report $out" \
                   "sweep --technique shadow-map --param size=16:32:2 --report $out" "bench --frames 1"; do
      # shellcheck disable=SC2086  # the command's words are split on purpose
      run ${command%% *} "$scene" ${command#* }
      status=$?
      what="$name: ${command%% *}"
      if [[ $status -ne 2 ]]; then fail "$what: exit $status, expected 2: $(head -c 300 "$work/stderr")"; continue; fi
      if [[ $(wc -l <"$work/stderr") -ne 1 ]]; then fail "$what: not one line: $(cat "$work/stderr")"; continue; fi
      if ! grep -qF -- "$expect" "$work/stderr"; then fail "$what: '$expect' not in: $(cat "$work/stderr")"; continue; fi
      if compgen -G "$out*" >/dev/null; then fail "$what: wrote $(compgen -G "$out*")"; rm -rf "$out"*; continue; fi
      pass
    done
    if [[ -n $canary && -e $corpus/$canary ]]; then fail "$name: a URI was expanded by a shell"; else pass; fi
  else
    for technique in $techniques; do
      run render "$scene" --technique "$technique" --width 64 --height 48 --out "$out-$technique.exr"
      status=$?
      if [[ $status -ne 0 ]]; then fail "$name: render $technique: exit $status: $(head -c 300 "$work/stderr")"
      elif [[ ! -s $out-$technique.exr ]]; then fail "$name: render $technique wrote no image"
      elif [[ -n $expect ]] && ! grep -qF -- "$expect" "$work/stderr"; then fail "$name: note '$expect' missing"
      else pass; fi
      rm -f "$out-$technique.exr"
    done
    run diff "$scene" --technique shadow-map --width 48 --height 32 --report "$out-diff" \
      && pass || fail "$name: diff: exit $?: $(head -c 300 "$work/stderr")"
    rm -rf "$out-diff"
  fi
done <"$corpus/manifest.tsv"

summary "hostile cli"
