#!/usr/bin/env bash
# Runs the lines of a study file (name, preset, overrides; tab-separated), two at a time,
# one thread each, into STUDY_DIR/NAME; a run whose summary.json exists is skipped, so a
# stopped study continues where it was. Every command is appended to STUDY_DIR/commands.log.
# Usage: docs/scripts/run_study.sh STUDY_FILE STUDY_DIR [RISER_CLI]
set -euo pipefail
study=${1:?usage: $0 STUDY_FILE STUDY_DIR [RISER_CLI]}
dir=${2:?usage: $0 STUDY_FILE STUDY_DIR [RISER_CLI]}
here=$(cd "$(dirname "$0")/../.." && pwd)
export RISER=${3:-$here/build/bin/riser} PRESETS=$here/presets DIR=$dir
mkdir -p "$dir"
run_one() {
  name=$1 preset=$2
  shift 2
  [ -f "$DIR/$name/summary.json" ] && { echo "skip $name"; return 0; }
  cmd="$RISER run $PRESETS/$preset.toml --out $DIR/$name -q --threads 1 --set output.particles_interval=0.5"
  cmd+=" --set output.gas_interval=0.5 --set statistics.profile_heights=[0.2,1.0,1.8] $*"
  echo "$(date +%FT%T) start $name: $cmd" >> "$DIR/commands.log"
  status=0
  $cmd > "$DIR/$name.log" 2>&1 || status=$?
  echo "$(date +%FT%T) end $name (exit $status)" >> "$DIR/commands.log"
}
export -f run_one
grep -v '^#' "$study" | grep -v '^$' | awk -F'\t' '{print $1; print $2; print $3}' |
  xargs -d '\n' -n 3 -P 2 bash -c 'run_one "$0" "$1" $2'
