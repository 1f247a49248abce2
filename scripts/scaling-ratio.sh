#!/bin/bash
# Measures issue 2's scaling target, the cost per collision at N = 10^5 over its cost at
# N = 10^3, for the granular gas at area fractions 0.05 and 0.3. Each round runs both
# sizes back to back, so that both see the same phase of this shared machine, and takes
# their ratio; the script prints the median and the best (lowest) ratio over the rounds
# (docs/performance.md). A round takes about 13 s: each case runs for at least 2 s.
#
# Part of the phases is the L3's: other tenants take more or less of it, and a random
# pointer chase through 16 MiB (the 10^5 gas's working set, on huge pages) measured from
# 95 to 160 ns a line over one morning. Each round starts with that chase,
# `BM_RandomLineFetch/16/1/1` for 0.2 s. The summary gives the chase's median and range,
# and the median ratio of the quieter half of the rounds (a chase at or below the
# median): a record of the phase each figure was taken in. (Time taken from this virtual
# machine as a whole slows 10^3 too; the chase does not see it.)
#
# With --interleaved, the two sizes of each area fraction run at once but in turns of
# 0.1 s (run-interleaved.sh), so that both see the same phases, not two moments 2 s apart.
#
#   scripts/scaling-ratio.sh [--interleaved] [BENCH] [ROUNDS]
#   scripts/scaling-ratio.sh build/bin/riser_bench 8
set -euo pipefail
here=$(dirname "$0")
source "$here/bench-awk.sh"
interleaved=0
if [[ ${1:-} == --interleaved ]]; then
  interleaved=1
  shift
fi
bench=${1:-build/bin/riser_bench} rounds=${2:-8}
[[ -x $bench ]] || { echo "scaling-ratio: $bench is not an executable (run make build)" >&2; exit 2; }
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "scaling-ratio: ROUNDS must be a positive integer, not '$rounds'" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for ((k = 1; k <= rounds; ++k)); do
  "$bench" --benchmark_filter='BM_RandomLineFetch/16/1/1$' --benchmark_min_time=0.2 2>/dev/null |
    awk -v round="$k" "$bench_awk_functions"'/^BM_RandomLineFetch/ {
      v = time_per_line_ns()
      if (v >= 0) print "chase", round, v
    }'
  if ((interleaved)); then
    for nu in 5 30; do
      small=$(printf '%q --benchmark_filter=%q' "$bench" "BM_GranularGas/$nu/1000/0/")
      large=$(printf '%q --benchmark_filter=%q' "$bench" "BM_GranularGas/$nu/100000/0/")
      # Alternate which size has the first turn.
      first=small second=large
      ((k % 2)) || { first=large second=small; }
      "$here/run-interleaved.sh" 0.1 "$work/first" "$work/second" "${!first}" "${!second}" >&2
      cat "$work/first" "$work/second"
    done
  else
    "$bench" --benchmark_filter='BM_GranularGas/(5|30)/(1000|100000)/0/' 2>/dev/null
  fi | awk -v round="$k" "$bench_awk_functions"'/^BM_GranularGas/ {
      v = collisions_rate()
      if (v >= 0) { split($1, name, "/"); print name[2], name[3], round, v }
    }'
done | awk "$bench_awk_functions"'
  $1 == "chase" { chase[$2] = $3; next }
  { rate[$1, $2, $3] = $4; fractions[$1] = 1; rounds[$3] = 1 }
  END {
    # The quieter half: the rounds whose chase took no longer than the median chase.
    chases = ""; m = 0
    for (r in chase) { chases = chases " " chase[r]; ++m }
    if (m > 0) quiet_limit = median(chases, m)
    printf "%-14s %10s %10s %14s %12s %7s %14s\n", "area fraction", "10^3 (M/s)", "10^5 (M/s)", "median ratio", "best ratio", "rounds", "quieter half"
    for (nu in fractions) {
      list = ""; small = ""; large = ""; quiet = ""; n = 0; q = 0; best = 1e9
      for (r in rounds) {
        a = rate[nu, 1000, r]; b = rate[nu, 100000, r]
        if (a == "" || b == "" || b == 0) continue
        ratio = a / b; list = list " " ratio; small = small " " a; large = large " " b; ++n
        if (ratio < best) best = ratio
        if (m > 0 && (r in chase) && chase[r] <= quiet_limit) { quiet = quiet " " ratio; ++q }
      }
      if (n == 0) { print "scaling-ratio: no complete round for area fraction " nu / 100 > "/dev/stderr"; exit 1 }
      half = q > 0 ? sprintf("%.2fx (%d)", median(quiet, q), q) : "-"
      printf "%-14.2f %10.3f %10.3f %13.2fx %11.2fx %7d %14s\n", nu / 100, median(small, n), median(large, n), median(list, n), best, n, half
    }
    if (m > 0) {
      lo = 1e9; hi = 0
      for (r in chase) { if (chase[r] < lo) lo = chase[r]; if (chase[r] > hi) hi = chase[r] }
      printf "chase through 16 MiB: %.0f ns a line (median), %.0f - %.0f over the rounds\n", quiet_limit, lo, hi
    }
  }'
