# Sourced by compare-bench.sh and scaling-ratio.sh: awk functions for Google Benchmark's
# console lines, to be put in front of an awk program.
#
# collisions_rate(): the current line's collisions_per_s counter in M/s, -1 without one.
# time_per_line_ns(): the current line's time_per_line counter (bench_memory.cpp) in ns,
#   -1 without one.
# median(list, n): the median of n numbers in a space-separated list.
# shellcheck disable=SC2034  # used by the scripts that source this file
bench_awk_functions='
  function collisions_rate(   f, v, unit) {
    for (f = 1; f <= NF; ++f) if ($f ~ /^collisions_per_s=/) {
      v = substr($f, 18); unit = substr(v, length(v) - 2, 1); v = substr(v, 1, length(v) - 3) + 0
      return unit == "k" ? v / 1000 : v
    }
    return -1
  }
  function time_per_line_ns(   f, v, unit) {
    for (f = 1; f <= NF; ++f) if ($f ~ /^time_per_line=/) {
      v = substr($f, 15); unit = v; sub(/^[0-9.e+-]+/, "", unit); v = substr(v, 1, length(v) - length(unit)) + 0
      if (unit == "ns") return v
      if (unit == "us") return v * 1000
      if (unit == "ms") return v * 1e6
      if (unit == "s") return v * 1e9
      return -1
    }
    return -1
  }
  function median(list, n,   a, i, j, t) {
    split(list, a, " ")
    for (i = 1; i <= n; ++i) for (j = i + 1; j <= n; ++j) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
    return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
  }
'
