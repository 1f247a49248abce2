#!/bin/bash
# Measures issue 2's scaling target, the cost per collision at N = 10^5 over its cost at
# N = 10^3, for the granular gas at area fractions 0.05 and 0.3. Each round runs both
# sizes back to back, so that both see the same phase of this shared machine, and takes
# their ratio; the script prints the median and the best (lowest) ratio over the rounds
# (docs/performance.md).
#
# (about 12 s a round: the cases run at least 2 s each).
#
#   scripts/scaling-ratio.sh [BENCH] [ROUNDS]
#   scripts/scaling-ratio.sh build/bin/riser_bench 8
set -euo pipefail
bench=${1:-build/bin/riser_bench} rounds=${2:-8}
[[ -x $bench ]] || { echo "scaling-ratio: $bench is not an executable (run make build)" >&2; exit 2; }
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "scaling-ratio: ROUNDS must be a positive integer, not '$rounds'" >&2; exit 2; }
for ((k = 1; k <= rounds; ++k)); do
  "$bench" --benchmark_filter='BM_GranularGas/(5|30)/(1000|100000)/0/' 2>/dev/null |
    awk -v round="$k" '/^BM_GranularGas/ {
      split($1, name, "/")
      for (f = 1; f <= NF; ++f) if ($f ~ /^collisions_per_s=/) {
        v = substr($f, 18); unit = substr(v, length(v) - 2, 1); v = substr(v, 1, length(v) - 3) + 0
        if (unit == "k") v /= 1000
        print name[2], name[3], round, v
      }
    }'
done | awk '
  function median(list, n,   a, i, j, t) {
    split(list, a, " ")
    for (i = 1; i <= n; ++i) for (j = i + 1; j <= n; ++j) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
    return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
  }
  { rate[$1, $2, $3] = $4; fractions[$1] = 1; rounds[$3] = 1 }
  END {
    printf "%-14s %10s %10s %14s %12s %7s\n", "area fraction", "10^3 (M/s)", "10^5 (M/s)", "median ratio", "best ratio", "rounds"
    for (nu in fractions) {
      list = ""; small = ""; large = ""; n = 0; best = 1e9
      for (r in rounds) {
        a = rate[nu, 1000, r]; b = rate[nu, 100000, r]
        if (a == "" || b == "" || b == 0) continue
        ratio = a / b; list = list " " ratio; small = small " " a; large = large " " b; ++n
        if (ratio < best) best = ratio
      }
      if (n == 0) { print "scaling-ratio: no complete round for area fraction " nu / 100 > "/dev/stderr"; exit 1 }
      printf "%-14.2f %10.3f %10.3f %13.2fx %11.2fx %7d\n", nu / 100, median(small, n), median(large, n), median(list, n), best, n
    }
  }'
