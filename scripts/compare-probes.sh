#!/bin/bash
# Compares two riser binaries on one stretch of a run: resumes both alternately from the
# same checkpoint, ROUNDS times, and prints each binary's minimum and median wall time and
# seconds per stage, and whether their particles.csv are the same bytes (an exact change
# must give the same). On the project's shared machine the speed swings by a factor of up
# to two within the hour, so only alternating pairs compare versions (docs/performance.md).
#
#   scripts/compare-probes.sh CHECKPOINT OLD_RISER NEW_RISER [ROUNDS] [UNTIL_S] [THREADS]
#   scripts/compare-probes.sh out/riser/checkpoint.rck /tmp/riser.old build/bin/riser 4 20.05 1
set -euo pipefail
if [[ $# -lt 3 ]]; then
  sed -n '2,9p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
checkpoint=$1 old=$2 new=$3 rounds=${4:-4} until=${5:-} threads=${6:-0}
[[ -f $checkpoint ]] || { echo "compare-probes: no checkpoint $checkpoint" >&2; exit 2; }
for bin in "$old" "$new"; do
  [[ -x $bin ]] || { echo "compare-probes: $bin is not an executable" >&2; exit 2; }
done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
until_args=()
[[ -n $until ]] && until_args=(--until "$until")
for ((k = 1; k <= rounds; ++k)); do
  for which in old new; do
    bin=$old
    [[ $which == new ]] && bin=$new
    rm -rf "$work/$which"
    "$bin" run --resume "$checkpoint" "${until_args[@]}" --threads "$threads" --out "$work/$which" -q >/dev/null
    cp "$work/$which/summary.json" "$work/$which.$k.json"
  done
done
python3 - "$work" "$rounds" <<'PY'
import json, statistics, sys
work, rounds = sys.argv[1], int(sys.argv[2])
for which in ("old", "new"):
    runs = [json.load(open(f"{work}/{which}.{k}.json")) for k in range(1, rounds + 1)]
    rows = [dict(wall=r["wall_time_s"], **r["stage_profile"]) for r in runs]
    keys = [k for k in rows[0] if max(r[k] for r in rows) > 0.01]
    print(which, " ".join(f"{k}={min(r[k] for r in rows):.3f}/{statistics.median(r[k] for r in rows):.3f}" for k in keys))
PY
if cmp -s "$work/old/particles.csv" "$work/new/particles.csv"; then
  echo "particles.csv: the same bytes"
else
  echo "particles.csv: different"
fi
