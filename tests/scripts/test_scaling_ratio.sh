#!/bin/bash
# scripts/scaling-ratio.sh, run one size after the other and interleaved, against a
# stand-in benchmark with known counters (the same in both modes): the medians,
# the best ratios, the quieter half (the rounds whose pointer chase took no longer than
# the median) and the chase's range; and a clear refusal of bad arguments.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
script=$here/../../scripts/scaling-ratio.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export FAKE_BENCH_STATE=$work/round
for mode in sequential --interleaved; do
  rm -f "$FAKE_BENCH_STATE"
  if [[ $mode == sequential ]]; then
    out=$("$script" "$here/fake_riser_bench.sh" 3)
  else
    out=$("$script" --interleaved "$here/fake_riser_bench.sh" 3)
  fi
  echo "$out"
  # Round ratios at 0.05: 1.5, 2.0, 1.375; at 0.3: 1.25, 1.5, 1.333. Chases 50, 150, 60 ns:
  # the quieter half is rounds 1 and 3.
  expect() {
    grep -qxF -- "$1" <<< "$out" || { echo "FAIL: missing line: $1"; exit 1; }
  }
  expect "$(printf "%-14.2f %10.3f %10.3f %13.2fx %11.2fx %7d %14s" 0.05 1.1 0.8 1.5 1.375 3 "1.44x (2)")"
  expect "$(printf "%-14.2f %10.3f %10.3f %13.2fx %11.2fx %7d %14s" 0.30 2.0 1.5 1.333333 1.25 3 "1.29x (2)")"
  expect "chase through 16 MiB: 60 ns a line (median), 50 - 150 over the rounds"
done
# Bad arguments: exit code 2 and a message naming the argument.
set +e
msg=$("$script" "$here/fake_riser_bench.sh" zero 2>&1); code=$?
set -e
[[ $code -eq 2 && $msg == *"ROUNDS must be a positive integer, not 'zero'"* ]] || { echo "FAIL: bad ROUNDS gave $code: $msg"; exit 1; }
set +e
msg=$("$script" "$work/no-such-bench" 1 2>&1); code=$?
set -e
[[ $code -eq 2 && $msg == *"no-such-bench is not an executable"* ]] || { echo "FAIL: missing bench gave $code: $msg"; exit 1; }
echo "PASS"
