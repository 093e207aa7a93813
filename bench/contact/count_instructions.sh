#!/usr/bin/env bash
# Instructions per proxy update (callgrind; the same count for the same binary and inputs, however
# loaded the machine is) for the sliding benchmark's scene, per mesh and finger radius, and the
# 1M / 1k ratio, and the state hash at the end of each run (the same bits before and after a change
# meant to keep every answer). Usage: bench/contact/count_instructions.sh [BUILD_DIR] [TICKS]
set -euo pipefail
build=${1:-build}
ticks=${2:-5000}
exe="$build/bench/contact/proxy_ticks"
source "$(dirname "${BASH_SOURCE[0]}")/../callgrind_check.sh"
need_callgrind "$exe" "configure with -DGRASPSIM_BENCHMARKS=ON and build"
printf '%-10s %-12s %14s   %-26s %s\n' "radius" "triangles" "instr/update" "(ratio)" "state hash"
for r in 0 5; do
  first=""
  for m in 0 1 2 3; do  # 3: the sphere tessellated within 0.01 mm (sphere_surface_mesh)
    out=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null \
      --toggle-collect='graspsim::contact::timed_update*' "$exe" "$m" "$r" "$ticks" 2>&1)
    total=$(printf '%s\n' "$out" | sed -n 's/.*Collected : \([0-9]*\).*/\1/p')
    tris=$(printf '%s\n' "$out" | sed -n 's/.*(\([0-9]*\) triangles).*/\1/p')
    hash=$(printf '%s\n' "$out" | sed -n 's/.*hash \([0-9a-f]*\).*/\1/p')
    per=$((total / ticks))
    [ -z "$first" ] && first=$per
    printf '%-10s %-12s %14s   %-26s %s\n' "$r mm" "$tris" "$per" \
      "($(awk -v a="$per" -v b="$first" 'BEGIN { printf "%.2f", a / b }') x the 1k figure)" "$hash"
  done
done
