#!/bin/bash
# Compares two riser_bench binaries on a noisy machine: runs them alternately, ROUNDS
# times, and prints per case each binary's median and best collisions per second and in
# how many rounds the second was faster. On the project's shared machine the speed swings
# by a third within minutes, so only alternating pairs compare versions fairly
# (docs/performance.md).
#
#   scripts/compare-bench.sh OLD_BENCH NEW_BENCH [ROUNDS] [FILTER] [MIN_TIME_S]
#   (MIN_TIME_S holds only for cases registered without a MinTime of their own: the
#   BM_GranularGas families run 1-2 s each whatever it says)
#   scripts/compare-bench.sh /tmp/riser_bench.old build/bin/riser_bench 8 'BM_GranularGas/(5|30)/10000/0'
set -euo pipefail
source "$(dirname "$0")/bench-awk.sh"
if [[ $# -lt 2 ]]; then
  sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
old=$1 new=$2 rounds=${3:-8} filter=${4:-'BM_GranularGas/(5|30)/10000/0'} min_time=${5:-0.3}
for bin in "$old" "$new"; do
  [[ -x $bin ]] || { echo "compare-bench: $bin is not an executable" >&2; exit 2; }
done
for ((k = 1; k <= rounds; ++k)); do
  for which in old new; do
    bin=$old
    [[ $which == new ]] && bin=$new
    "$bin" --benchmark_filter="$filter" --benchmark_min_time="$min_time" 2>/dev/null |
      awk -v which="$which" -v round="$k" "$bench_awk_functions"'/^BM_/ {
        v = collisions_rate()
        if (v >= 0) { split($1, name, "/min_time"); print name[1], which, round, v }
      }'
  done
done | sort -k1,1 -k2,2 -k3,3n | awk "$bench_awk_functions"'
  { key = $1 SUBSEP $2; runs[key] = runs[key] " " $4; count[key]++; if ($4 > best[key]) best[key] = $4
    value[$1, $2, $3] = $4; cases[$1] = 1; last_round[$1] = $3 }
  END {
    printf "%-40s %12s %12s %12s %12s %10s\n", "case (M collisions/s)", "old median", "new median", "old best", "new best", "new faster"
    for (c in cases) {
      wins = 0
      for (r = 1; r <= last_round[c]; ++r) wins += value[c, "new", r] > value[c, "old", r]
      printf "%-40s %12.3f %12.3f %12.3f %12.3f %7d / %d\n", c, median(runs[c SUBSEP "old"], count[c SUBSEP "old"]),
             median(runs[c SUBSEP "new"], count[c SUBSEP "new"]), best[c SUBSEP "old"], best[c SUBSEP "new"], wins, last_round[c]
    }
  }'
