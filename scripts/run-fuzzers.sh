#!/usr/bin/env bash
# Runs the libFuzzer targets (make test-fuzz): RUNS mutated inputs each, seeded with the
# presets and the test scenes (scene), the overrides the study and the docs use
# (overrides) and a checkpoint of the mini riser (checkpoint), after running once each of
# the inputs of fuzz/seeds (each one that once failed). A crash, a sanitizer report or a
# timeout fails; the reproducer is left in the fuzz build directory.
# Usage: scripts/run-fuzzers.sh RISER_CLI FUZZ_BUILD_DIR RUNS
set -euo pipefail
riser=$1 dir=$2 runs=$3
root=$(cd "$(dirname "$0")/.." && pwd)
corpus=$dir/corpus
rm -rf "$corpus"
mkdir -p "$corpus/scene" "$corpus/overrides" "$corpus/checkpoint" "$dir/artifacts"
cp "$root"/presets/*.toml "$root"/tests/data/*.toml "$corpus/scene/"
# One file per line of the study's run list (its --set values, one per line), and a few
# the user guide shows.
n=0
grep -v '^#' "$root/docs/scripts/paper-study.txt" | cut -f3 | grep -- --set | while read -r line; do
  n=$((n + 1))
  sed 's/--set /\n/g' <<< "$line" | sed 's/^ *//; s/ *$//' | grep . > "$corpus/overrides/study-$n" || true
done
printf 'statistics.profile_heights=[0.02,0.05]\nstatistics.batches=4\nstatistics.interval=1e-4\n' > "$corpus/overrides/statistics"
printf 'forces.shear_lift=true\nforces.magnus_lift=true\nforces.fluid_torque=true\n' > "$corpus/overrides/lift"
printf 'output.paraview_interval=0.01\noutput.checkpoint_interval=0.005\ntime.end=0.01\n' > "$corpus/overrides/output"
printf 'collision.collapse_model=normal_speed\ncollision.min_normal_speed=0.01\ncollision.beta0=0.3\n' > "$corpus/overrides/remedy"

# A real checkpoint, as a whole file (first byte even) and as its bare payload (odd).
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$riser" run "$root/tests/data/mini-riser.toml" --until 0.002 -q --out "$tmp/run"
{ printf '\0'; cat "$tmp/run/checkpoint.rck"; } > "$corpus/checkpoint/file"
# The header is 28 bytes: magic (8), version (4), byte-order mark (4), length (8), CRC (4).
{ printf '\1'; tail -c +29 "$tmp/run/checkpoint.rck"; } > "$corpus/checkpoint/payload"
max_len=$(( $(stat -c %s "$corpus/checkpoint/file") + 1024 ))

export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
limits=(-timeout=20 -rss_limit_mb=4096)
# The seeds run alone, not in the corpus: mutants of a slow input are slow too, and would
# spend the run's time there instead of on new paths.
for target in scene overrides checkpoint; do
  seeds=("$root/fuzz/seeds/$target"/*)
  [ -e "${seeds[0]}" ] || continue
  echo "fuzz: $target, ${#seeds[@]} regression seeds"
  "$dir/bin/fuzz_$target" "${limits[@]}" "${seeds[@]}" 2> "$dir/fuzz_${target}_seeds.log" \
    || { tail -n 60 "$dir/fuzz_${target}_seeds.log"; echo "fuzz: $target seeds FAILED"; exit 1; }
done
for target in scene overrides checkpoint; do
  len=8192
  [ "$target" = checkpoint ] && len=$max_len
  echo "fuzz: $target, $runs inputs"
  "$dir/bin/fuzz_$target" -runs="$runs" -max_len="$len" "${limits[@]}" -print_final_stats=1 \
    -artifact_prefix="$dir/artifacts/$target-" "$corpus/$target" 2> "$dir/fuzz_$target.log" \
    || { tail -n 60 "$dir/fuzz_$target.log"; echo "fuzz: $target FAILED (log: $dir/fuzz_$target.log)"; exit 1; }
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$dir/fuzz_$target.log" | sed "s/^/fuzz: $target: /"
done
echo "fuzz: no crash"
