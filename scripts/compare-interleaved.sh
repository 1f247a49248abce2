#!/bin/bash
# Compares two riser binaries on one scene by CPU time, the two runs interleaved in turns
# of 0.1 s (run-interleaved.sh), so that both see the same phases of this shared machine
# (alternating whole runs leave each pair minutes of its swings apart). The same binary
# against itself measured within 2 % a round, 0.5 % over six (docs/performance.md). Each
# round prints both CPU times (set-up included), their ratio and whether the particles.csv
# are the same bytes; then the median ratio and how often the new binary took less time.
#
#   scripts/compare-interleaved.sh OLD_RISER NEW_RISER SCENE UNTIL [ROUNDS]
#   scripts/compare-interleaved.sh /tmp/riser.old build/bin/riser \
#       bench/scenes/gas-0.05-100k.toml 0.12 6
set -euo pipefail
source "$(dirname "$0")/bench-awk.sh"
if [[ $# -lt 4 ]]; then
  sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
old=$1 new=$2 scene=$3 until=$4 rounds=${5:-4}
for bin in "$old" "$new"; do
  [[ -x $bin ]] || { echo "compare-interleaved: $bin is not an executable" >&2; exit 2; }
done
[[ -r $scene ]] || { echo "compare-interleaved: cannot read the scene $scene" >&2; exit 2; }
[[ $rounds =~ ^[1-9][0-9]*$ ]] || { echo "compare-interleaved: ROUNDS must be a positive integer, not '$rounds'" >&2; exit 2; }
here=$(dirname "$0")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The children's CPU seconds (user + system) from the `times` line a command wrote.
cpu_seconds() {
  awk 'NR == 2 {
    t = 0
    for (f = 1; f <= 2; ++f) { split($f, p, "m"); sub(/s$/, "", p[2]); t += p[1] * 60 + p[2] }
    printf "%.3f", t
  }' "$1"
}
run_command() {  # binary, name
  printf '%q run %q --until %q --out %q >%q 2>&1; s=$?; times >%q; exit $s' \
    "$1" "$scene" "$until" "$work/$2" "$work/$2.log" "$work/$2.times"
}
printf "%-6s %10s %10s %9s %s\n" "round" "old (s)" "new (s)" "new/old" "particles.csv"
for ((k = 1; k <= rounds; ++k)); do
  rm -rf "$work/old" "$work/new"
  # Alternate which one starts, so that neither always has the first turn.
  first=old second=new
  ((k % 2)) || { first=new second=old; }
  "$here/run-interleaved.sh" 0.1 "$work/a.out" "$work/b.out" \
    "$(run_command "${!first}" "$first")" "$(run_command "${!second}" "$second")" ||
    { echo "compare-interleaved: a run failed (round $k):" >&2; cat "$work/old.log" "$work/new.log" >&2; exit 1; }
  t_old=$(cpu_seconds "$work/old.times") t_new=$(cpu_seconds "$work/new.times")
  same=different
  cmp -s "$work/old/particles.csv" "$work/new/particles.csv" && same=same
  printf "%-6d %10.2f %10.2f %9.4f %s\n" "$k" "$t_old" "$t_new" "$(awk -v a="$t_old" -v b="$t_new" 'BEGIN { print b / a }')" "$same"
done | tee "$work/rounds.txt"
awk "$bench_awk_functions"'
  { list = list " " $4; ++n; faster += $4 < 1 }
  END { printf "median new/old %.4f over %d rounds; the new binary took less time in %d of %d\n", median(list, n), n, faster, n }
' "$work/rounds.txt"
