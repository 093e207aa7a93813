#!/usr/bin/env bash
# Instructions per tick of the pinch side by side (callgrind: not moved by a loaded machine):
# graspsim's tick with the hand and with bare proxies, and MuJoCo's mj_step with its default soft
# contacts and with stiff ones, with the ratios graspsim / MuJoCo.
# Usage: bench/mujoco/count_instructions.sh [BUILD_DIR] [TICKS]
set -euo pipefail
build=${1:-build}
ticks=${2:-6000}
exe="$build/bench/mujoco/bench_pinch_vs_mujoco"
source "$(dirname "${BASH_SOURCE[0]}")/../callgrind_check.sh"
need_callgrind "$exe" "install libmujoco-dev, configure, build"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
inclusive() { awk -v pat="$1" 'index($0, pat) { gsub(",", "", $1); print $1; found = 1; exit } END { if (!found) print 0 }' "$2"; }
printf '%-8s %16s %16s %16s %14s %14s\n' "MuJoCo" "graspsim+hand" "graspsim bare" "mj_step" "hand/MuJoCo" "bare/MuJoCo"
for which in soft stiff; do
  valgrind --tool=callgrind --callgrind-out-file="$work/out" --toggle-collect='*graspsim_tick_with_hand*' \
    --toggle-collect='*graspsim_tick_bare*' --toggle-collect='*mujoco_step*' "$exe" --ticks "$ticks" --mujoco "$which" > /dev/null 2>&1
  callgrind_annotate --inclusive=yes --threshold=100 "$work/out" > "$work/ann" 2>/dev/null
  hand=$(( $(inclusive 'graspsim_tick_with_hand(' "$work/ann") / ticks ))
  bare=$(( $(inclusive 'graspsim_tick_bare(' "$work/ann") / ticks ))
  mj=$(( $(inclusive 'mujoco_step(' "$work/ann") / ticks ))
  printf '%-8s %16s %16s %16s %14s %14s\n' "$which" "$hand" "$bare" "$mj" \
    "$(awk -v a="$hand" -v b="$mj" 'BEGIN { printf "%.3f", a / b }')" "$(awk -v a="$bare" -v b="$mj" 'BEGIN { printf "%.3f", a / b }')"
done
