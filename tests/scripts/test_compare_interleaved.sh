#!/bin/bash
# scripts/run-interleaved.sh and scripts/compare-interleaved.sh with stand-in commands:
# both commands run to the end, in turns, with their outputs and exit status kept; the
# comparison prints a line per round, says whether the particles.csv are the same bytes,
# summarises, and refuses bad arguments and failed runs clearly.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
scripts=$here/../../scripts
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# Two commands in turns: both finish, each output in its own file.
"$scripts/run-interleaved.sh" 0.05 "$work/a" "$work/b" \
  'for i in 1 2 3; do echo a$i; sleep 0.02; done' 'echo b1; exit 0'
[[ $(cat "$work/a") == $'a1\na2\na3' && $(cat "$work/b") == b1 ]] || fail "outputs $(cat "$work/a") / $(cat "$work/b")"
# A failing command's status comes back.
set +e
"$scripts/run-interleaved.sh" 0.05 "$work/a" "$work/b" 'exit 0' 'exit 3'; code=$?
set -e
[[ $code -eq 3 ]] || fail "exit status $code, expected 3"
# In turns: two busy loops that log as they go leave blocks of lines, each the work of
# one turn (while one runs, the other is stopped), more than one block each.
busy='for i in $(seq 1 40); do echo %s >> '"$work"'/turns; for ((j = 0; j < 3000; ++j)); do :; done; done'
"$scripts/run-interleaved.sh" 0.05 "$work/a" "$work/b" "$(printf "$busy" A)" "$(printf "$busy" B)"
blocks=$(uniq "$work/turns" | wc -l)
[[ $(grep -c A "$work/turns") -eq 40 && $(grep -c B "$work/turns") -eq 40 ]] || fail "the loops did not finish"
[[ $blocks -ge 4 ]] || fail "$blocks blocks of turns: $(uniq -c "$work/turns" | tr '\n' ' ')"

# The comparison: same bytes, then different ones.
touch "$work/scene.toml"
out=$("$scripts/compare-interleaved.sh" "$here/fake_riser.sh" "$here/fake_riser.sh" "$work/scene.toml" 0.1 3)
echo "$out"
[[ $(grep -c ' same$' <<< "$out") -eq 3 ]] || fail "expected three rounds with the same particles.csv"
grep -qE '^median new/old [0-9.]+ over 3 rounds; the new binary took less time in [0-3] of 3$' <<< "$out" || fail "no summary"
cp "$here/fake_riser.sh" "$work/fake_new.sh"
sed -i 's/FAKE_RISER_CONTENT:-same/FAKE_RISER_CONTENT:-changed/' "$work/fake_new.sh"
out=$("$scripts/compare-interleaved.sh" "$here/fake_riser.sh" "$work/fake_new.sh" "$work/scene.toml" 0.1 1)
grep -q ' different$' <<< "$out" || fail "different particles.csv not noticed: $out"

# Bad arguments and failed runs.
set +e
msg=$("$scripts/compare-interleaved.sh" "$here/fake_riser.sh" "$work/none" "$work/scene.toml" 0.1 2>&1); code=$?
[[ $code -eq 2 && $msg == *"none is not an executable"* ]] || fail "missing binary gave $code: $msg"
msg=$("$scripts/compare-interleaved.sh" "$here/fake_riser.sh" "$here/fake_riser.sh" "$work/no.toml" 0.1 2>&1); code=$?
[[ $code -eq 2 && $msg == *"cannot read the scene"* ]] || fail "missing scene gave $code: $msg"
msg=$("$scripts/compare-interleaved.sh" "$here/fake_riser.sh" "$here/fake_riser.sh" "$work/scene.toml" 0.1 0 2>&1); code=$?
[[ $code -eq 2 && $msg == *"ROUNDS must be a positive integer, not '0'"* ]] || fail "bad ROUNDS gave $code: $msg"
msg=$(FAKE_RISER_FAIL=1 "$scripts/compare-interleaved.sh" "$here/fake_riser.sh" "$here/fake_riser.sh" "$work/scene.toml" 0.1 1 2>&1); code=$?
[[ $code -ne 0 && $msg == *"a run failed (round 1)"* && $msg == *"dt = -1"* ]] || fail "failed run gave $code: $msg"
msg=$("$scripts/run-interleaved.sh" x "$work/a" "$work/b" true true 2>&1); code=$?
[[ $code -eq 2 && $msg == *"SLICE must be a number of seconds, not 'x'"* ]] || fail "bad SLICE gave $code: $msg"
set -e
echo PASS
