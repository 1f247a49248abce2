#!/bin/bash
# Runs two commands at once but never together, in turns of SLICE seconds on one core:
# each in a process group of its own, stopped (SIGSTOP) while the other runs. Both then
# see the same phases of this shared machine, which swing its speed by a third within
# minutes (docs/performance.md), and a comparison of their CPU times, or of the rates a
# benchmark computes from its CPU time, is not a comparison of two moments. Each turn
# leaves the next command's caches cold, which costs both alike.
#
#   scripts/run-interleaved.sh SLICE OUT_A OUT_B 'COMMAND A' 'COMMAND B'
#
# Each command runs under `bash -c`, its stdout and stderr go to OUT_A / OUT_B, and the
# script exits with the first non-zero exit status of the two (0 if both succeed).
set -euo pipefail
if [[ $# -ne 5 ]]; then
  sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
slice=$1 out_a=$2 out_b=$3 cmd_a=$4 cmd_b=$5
[[ $slice =~ ^[0-9]*\.?[0-9]+$ ]] || { echo "run-interleaved: SLICE must be a number of seconds, not '$slice'" >&2; exit 2; }
core=$(($(nproc) - 1))  # the last core, for both
started=
start_stopped() {  # command, output: starts it stopped; its process group in $started
  # A child of this shell (not of a command substitution), so that it can be waited for.
  setsid taskset -c "$core" bash -c "kill -STOP \$\$; exec bash -c \"\$0\"" "$1" >"$2" 2>&1 &
  started=$!
  # setsid runs the command in the process it starts (we are not a group leader), so the
  # group is that process's; wait until it has stopped itself.
  until [[ $(ps -o stat= -p "$started" 2>/dev/null) == T* ]]; do
    kill -0 "$started" 2>/dev/null || break
    sleep 0.01
  done
}
start_stopped "$cmd_a" "$out_a"
a=$started
start_stopped "$cmd_b" "$out_b"
b=$started
trap 'kill -CONT -- -"$a" -"$b" 2>/dev/null; kill -- -"$a" -"$b" 2>/dev/null' INT TERM
alive() { kill -0 "$1" 2>/dev/null && [[ $(ps -o stat= -p "$1" 2>/dev/null) != Z* ]]; }
turn=$a other=$b
while alive "$a" || alive "$b"; do
  alive "$turn" || { t=$turn; turn=$other; other=$t; }
  kill -CONT -- -"$turn" 2>/dev/null || true
  sleep "$slice"
  kill -STOP -- -"$turn" 2>/dev/null || true
  t=$turn; turn=$other; other=$t
done
status=0
wait "$a" || status=$?
if [[ $status -eq 0 ]]; then wait "$b" || status=$?; else wait "$b" || true; fi
exit "$status"
