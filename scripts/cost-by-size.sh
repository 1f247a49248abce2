#!/bin/bash
# The granular gas's cost per collision against the particle count, from one run of
# BM_GranularGasLookAhead (the look-ahead forced off and on), as a CSV for
# `riser plot table`: for each N, the nanoseconds per collision and the cost relative to
# N = 10^3 without the look-ahead (what the engine runs there), for area fractions 0.05
# and 0.3; and issue 2's target, 1.5 (docs/performance.md). Takes about 2 minutes.
#
#   scripts/cost-by-size.sh [BENCH] [OUT.csv]
#   scripts/cost-by-size.sh build/bin/riser_bench cost-by-size.csv
#   build/bin/riser plot table cost-by-size.csv --x 'log10 N' \
#       --y '0.05 look-ahead off' '0.05 look-ahead on' '0.3 look-ahead off' '0.3 look-ahead on' \
#       'target 1.5x' -o cost-by-size.png
set -euo pipefail
here=$(dirname "$0")
source "$here/bench-awk.sh"
bench=${1:-build/bin/riser_bench} out=${2:-cost-by-size.csv}
[[ -x $bench ]] || { echo "cost-by-size: $bench is not an executable (run make build)" >&2; exit 2; }
tmp=$(mktemp "$out.XXXXXX")
trap 'rm -f "$tmp"' EXIT
echo "# $bench --benchmark_filter=BM_GranularGasLookAhead/, $(date -u '+%Y-%m-%d %H:%M UTC')" > "$tmp"
"$bench" --benchmark_filter='BM_GranularGasLookAhead/' 2>/dev/null | awk "$bench_awk_functions"'
  /^BM_GranularGasLookAhead\// {
    v = collisions_rate()
    if (v <= 0) next
    split($1, name, "/")  # BM_.../fraction %/N/cell size/look-ahead/...
    ns[name[2], name[3], name[5]] = 1000 / v
    if (!(name[3] in seen)) { seen[name[3]] = 1; sizes[++count] = name[3] }
  }
  END {
    if (count == 0 || !((5, 1000, 0) in ns) || !((30, 1000, 0) in ns)) {
      print "cost-by-size: the benchmark printed no BM_GranularGasLookAhead rates at N = 1000" > "/dev/stderr"
      exit 1
    }
    print "N,log10 N,ns 0.05 off,ns 0.05 on,ns 0.3 off,ns 0.3 on," \
          "0.05 look-ahead off,0.05 look-ahead on,0.3 look-ahead off,0.3 look-ahead on,target 1.5x"
    for (k = 1; k <= count; ++k) {
      n = sizes[k]
      line = n "," sprintf("%.4f", log(n) / log(10))
      for (f = 5; f <= 30; f += 25) for (la = 0; la <= 1; ++la) line = line "," sprintf("%.1f", ns[f, n, la])
      for (f = 5; f <= 30; f += 25) for (la = 0; la <= 1; ++la)
        line = line "," sprintf("%.3f", ns[f, n, la] / ns[f, 1000, 0])
      print line ",1.5"
    }
  }' >> "$tmp"
mv "$tmp" "$out"
trap - EXIT
echo "cost-by-size: wrote $out" >&2
