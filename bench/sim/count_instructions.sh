#!/usr/bin/env bash
# Instructions per sim step (callgrind; the same count for the same binary and inputs, however
# loaded the machine is) for bench/sim's scenes, and the state hash at the end of each run (the
# same bits before and after a change meant to keep every answer).
# Usage: bench/sim/count_instructions.sh [BUILD_DIR] [STEPS] [SCENE...]
#   SCENE: mixed boxes pile (the default), boxes_soft tower20 tower6 (the soft step; step_ticks.cpp)
#   SOFT_SETTINGS="SUBSTEPS SOFT RELAX" (environment): the soft step's settings for its scenes
set -euo pipefail
build=${1:-build}
steps=${2:-500}
shift $(( $# < 2 ? $# : 2 ))
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(mixed boxes pile)
exe="$build/bench/sim/step_ticks"
source "$(dirname "${BASH_SOURCE[0]}")/../callgrind_check.sh"
need_callgrind "$exe" "configure with -DGRASPSIM_BENCHMARKS=ON and build"
printf '%-10s %14s   %s\n' "scene" "instr/step" "manifolds and state hash"
for scene in "${scenes[@]}"; do
  out=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null \
    --toggle-collect='graspsim::sim::timed_step*' "$exe" "$scene" "$steps" ${SOFT_SETTINGS:-} 2>&1)
  total=$(printf '%s\n' "$out" | sed -n 's/.*Collected : \([0-9]*\).*/\1/p')
  tail=$(printf '%s\n' "$out" | sed -n 's/.*steps: \(.*\)/\1/p')
  printf '%-10s %14s   %s\n' "$scene" "$((total / steps))" "$tail"
done
