#!/bin/bash
# Stands in for riser_bench in test_scaling_ratio.sh: prints Google Benchmark console lines
# with known counters, a different set each round (the round is counted in the file
# $FAKE_BENCH_STATE, advanced by each pointer chase, which starts a round). For
# test_cost_by_size.sh, the look-ahead family at two sizes.
set -euo pipefail
filter=
for arg in "$@"; do
  case $arg in --benchmark_filter=*) filter=${arg#--benchmark_filter=} ;; esac
done
if [[ $filter == BM_GranularGasLookAhead* ]]; then
  # In the benchmark's order: the fraction varies fastest, then N, then the look-ahead.
  echo "BM_GranularGasLookAhead/5/1000/0/0/min_time:2.000      0.33 ms      0.33 ms    6000 collisions_per_s=1.25M/s"
  echo "BM_GranularGasLookAhead/30/1000/0/0/min_time:2.000     0.19 ms      0.19 ms   10000 collisions_per_s=2.5M/s"
  echo "BM_GranularGasLookAhead/5/100000/0/0/min_time:2.000    47.2 ms      47.2 ms      40 collisions_per_s=500k/s"
  echo "BM_GranularGasLookAhead/30/100000/0/0/min_time:2.000   25.2 ms      25.2 ms      80 collisions_per_s=1M/s"
  echo "BM_GranularGasLookAhead/5/1000/0/1/min_time:2.000      0.33 ms      0.33 ms    6000 collisions_per_s=1M/s"
  echo "BM_GranularGasLookAhead/30/1000/0/1/min_time:2.000     0.19 ms      0.19 ms   10000 collisions_per_s=2M/s"
  echo "BM_GranularGasLookAhead/5/100000/0/1/min_time:2.000    47.2 ms      47.2 ms      40 collisions_per_s=1M/s"
  echo "BM_GranularGasLookAhead/30/100000/0/1/min_time:2.000   25.2 ms      25.2 ms      80 collisions_per_s=2M/s"
  exit 0
fi
state=${FAKE_BENCH_STATE:?}
round=$(cat "$state" 2>/dev/null || echo 0)
if [[ $filter == BM_RandomLineFetch* ]]; then
  round=$((round + 1))
  echo "$round" > "$state"
  chase=(50.0ns 0.15us 60.0ns)
  echo "BM_RandomLineFetch/16/1/1       97.0 us         97.0 us        10000 lines_per_s=10.5M/s time_per_line=${chase[round - 1]}"
  exit 0
fi
# Per round: 0.05 at 10^3 and 10^5, then 0.3 at 10^3 and 10^5.
rates=("1.2M/s 800k/s 2.0M/s 1.6M/s" "1.0M/s 500k/s 1.8M/s 1.2M/s" "1.1M/s 0.8M/s 2.0M/s 1.5M/s")
read -r a b c d <<< "${rates[round - 1]}"
echo "BM_GranularGas/5/1000/0/min_time:2.000        100 ms         100 ms           20 collisions_per_s=$a crossings_per_collision=5.2"
echo "BM_GranularGas/5/100000/0/min_time:2.000      900 ms         900 ms            3 collisions_per_s=$b crossings_per_collision=5.2"
echo "BM_GranularGas/30/1000/0/min_time:2.000        50 ms          50 ms           40 collisions_per_s=$c crossings_per_collision=1.3"
echo "BM_GranularGas/30/100000/0/min_time:2.000     500 ms         500 ms            4 collisions_per_s=$d crossings_per_collision=1.3"
