#!/bin/bash
# Stands in for riser in test_compare_interleaved.sh: `run SCENE --until T --out DIR`
# spins for a moment of CPU and writes DIR/particles.csv, whose content is
# $FAKE_RISER_CONTENT (default "same"); $FAKE_RISER_FAIL=1 makes it fail like a bad scene.
set -euo pipefail
[[ ${1:-} == run ]] || { echo "fake riser: expected 'run'" >&2; exit 2; }
out=
while [[ $# -gt 0 ]]; do
  case $1 in --out) out=$2; shift ;; esac
  shift
done
if [[ ${FAKE_RISER_FAIL:-0} == 1 ]]; then
  echo "riser: scene.toml: [time] dt = -1: must be > 0" >&2
  exit 2
fi
for ((i = 0; i < 20000; ++i)); do :; done
mkdir -p "$out"
echo "${FAKE_RISER_CONTENT:-same}" > "$out/particles.csv"
