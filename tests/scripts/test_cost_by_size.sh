#!/bin/bash
# scripts/cost-by-size.sh against a stand-in benchmark with known rates: nanoseconds per
# collision and the cost relative to N = 10^3 without the look-ahead, one row per size in
# the benchmark's order, a CSV that `riser plot table` reads; and a clear refusal of a
# missing benchmark. The first line says which benchmark made it, and when.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
script=$here/../../scripts/cost-by-size.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export FAKE_BENCH_STATE=$work/round
"$script" "$here/fake_riser_bench.sh" "$work/cost.csv"
cat "$work/cost.csv"
expect() {
  grep -qxF -- "$1" "$work/cost.csv" || { echo "FAIL: missing line: $1"; exit 1; }
}
expect "N,log10 N,ns 0.05 off,ns 0.05 on,ns 0.3 off,ns 0.3 on,0.05 look-ahead off,0.05 look-ahead on,0.3 look-ahead off,0.3 look-ahead on,target 1.5x"
# 1.25 M/s is 800 ns, 1 M/s 1000 ns; 2.5 M/s 400 ns, 2 M/s 500 ns.
expect "1000,3.0000,800.0,1000.0,400.0,500.0,1.000,1.250,1.000,1.250,1.5"
# 500 k/s 2000 ns, 1 M/s 1000 ns; 1 M/s 1000 ns, 2 M/s 500 ns.
expect "100000,5.0000,2000.0,1000.0,1000.0,500.0,2.500,1.250,2.500,1.250,1.5"
[[ $(head -1 "$work/cost.csv") == "# $here/fake_riser_bench.sh --benchmark_filter=BM_GranularGasLookAhead/, "* ]] ||
  { echo "FAIL: the first line does not say where the figures come from"; exit 1; }
[[ $(wc -l < "$work/cost.csv") -eq 4 ]] || { echo "FAIL: expected a comment, a header and two rows"; exit 1; }
[[ -z $(find "$work" -name 'cost.csv.*') ]] || { echo "FAIL: a temporary file was left"; exit 1; }
set +e
msg=$("$script" "$work/no-such-bench" "$work/x.csv" 2>&1); code=$?
set -e
[[ $code -eq 2 && $msg == *"no-such-bench is not an executable"* && ! -e $work/x.csv ]] ||
  { echo "FAIL: missing bench gave $code: $msg"; exit 1; }
echo "PASS"
