#!/usr/bin/env bash
# Instructions per tick (callgrind: the same count for the same binary and inputs however loaded
# the machine is) of the benchmark scenes after the pinch's warm-up, split into the contact,
# avatar and sim stages, with each scene's ratio to the first of its group and the state hash at
# the end of each run. Usage: bench/session/count_instructions.sh [BUILD_DIR] [TICKS] [SCENE...]
# (SCENE as session_ticks takes it; default: the scenes the targets of bench/README.md name).
set -euo pipefail
build=${1:-build}
ticks=${2:-2000}
shift $(( $# > 2 ? 2 : $# ))
exe="$build/bench/session/session_ticks"
source "$(dirname "${BASH_SOURCE[0]}")/../callgrind_check.sh"
need_callgrind "$exe" "configure with -DGRASPSIM_BENCHMARKS=ON and build"
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(pinch objects:1 objects:100 "|" mesh-pinch:16:0 mesh-pinch:500:0 "|" mesh-pinch:16:5
  mesh-pinch:500:5 "|" mesh-slide:16:0 mesh-slide:500:0 "|" mesh-slide:16:5 mesh-slide:500:5)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# inclusive instructions of the first function whose name contains $1, in annotate output $2
inclusive() { awk -v pat="$1" 'index($0, pat) { gsub(",", "", $1); print $1; found = 1; exit } END { if (!found) print 0 }' "$2"; }
printf '%-20s %12s %12s %12s %12s %12s   %s\n' "scene" "instr/tick" "contact" "contact/f" "avatar" "sim" "(ratio) state hash"
first=""
for s in "${scenes[@]}"; do
  if [ "$s" = "|" ]; then first=""; continue; fi
  log=$(valgrind --tool=callgrind --callgrind-out-file="$work/out" --toggle-collect='*measured_ticks*' "$exe" "$s" "$ticks" 2>&1)
  callgrind_annotate --inclusive=yes --threshold=100 "$work/out" > "$work/ann" 2>/dev/null
  total=$(printf '%s\n' "$log" | sed -n 's/.*Collected : \([0-9]*\).*/\1/p')
  fingers=$(printf '%s\n' "$log" | sed -n 's/.* \([0-9]*\) fingers,.*/\1/p')
  hash=$(printf '%s\n' "$log" | sed -n 's/.*state hash \([0-9a-f]*\).*/\1/p')
  per=$((total / ticks))
  contact=$(( $(inclusive 'stages::touch_objects(' "$work/ann") / ticks ))
  avatar=$(( $(inclusive 'stages::follow_with_hand(' "$work/ann") / ticks ))
  sim=$(( $(inclusive 'stages::step_objects(' "$work/ann") / ticks ))
  [ -z "$first" ] && first=$per
  printf '%-20s %12s %12s %12s %12s %12s   (%s) %s\n' "$s" "$per" "$contact" "$((contact / fingers))" "$avatar" "$sim" \
    "$(awk -v a="$per" -v b="$first" 'BEGIN { printf "%.2f", a / b }')" "$hash"
done
