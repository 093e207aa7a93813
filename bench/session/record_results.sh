#!/usr/bin/env bash
# Records the combined tick's results under bench/results/: the stage benchmarks (Google
# Benchmark CSV), the four sweeps of graspsim bench, and the pinch side by side with MuJoCo (when
# built). Each CSV is only the CSV; the machine and the command that made it are in the .txt of
# the same name. Measures at SCHED_FIFO 80 where permitted (the real-time loop's priority), so
# that other work on the machine does not make the tails. Usage: bench/session/record_results.sh [BUILD_DIR]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${1:-"$here/build"}
out="$here/bench/results"
mkdir -p "$out"
fifo=(); chrt -f 80 true 2>/dev/null && fifo=(chrt -f 80)
machine() {  # $1: the .txt to write, $2...: the command
  local txt=$1; shift
  {
    echo "command: $*"
    echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
    echo "commit: $(git -C "$here" rev-parse --short HEAD)$(git -C "$here" diff --quiet -- . ':!bench/results' || echo ' (with local changes)')"
    echo "machine: $(nproc) x $(lscpu | sed -n 's/^Model name: *//p'), $(uname -sr)"
    echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
    echo "scheduling: ${fifo[*]:-default}"
  } > "$txt"
}

# Google Benchmark's CSV file opens with its context lines; the CSV proper starts at "name,"
cmd=("$build/bench/session/bench_session" --benchmark_out="$out/.session_stages.raw" --benchmark_out_format=csv)
machine "$out/session_stages.txt" "${fifo[@]}" "${cmd[@]}"
"${fifo[@]}" "${cmd[@]}" > /dev/null
sed -n '/^name,/,$p' "$out/.session_stages.raw" > "$out/session_stages.csv"
rm -f "$out/.session_stages.raw"

cmd=("$build/scenes/graspsim" bench --sweep --realtime-priority --out "$out/.sweep")
machine "$out/sweep.txt" "${cmd[@]}"
"${cmd[@]}" > "$out/.sweep.log"
for s in mesh objects fingers synergies; do cp "$out/.sweep/$s.csv" "$out/sweep_$s.csv"; done
rm -rf "$out/.sweep" "$out/.sweep.log"

if [ -x "$build/bench/mujoco/bench_pinch_vs_mujoco" ]; then
  cmd=("$build/bench/mujoco/bench_pinch_vs_mujoco" --realtime-priority --csv "$out/pinch_vs_mujoco.csv" --ratios-csv "$out/pinch_vs_mujoco_ratios.csv")
  machine "$out/pinch_vs_mujoco.txt" "${cmd[@]}"
  "${cmd[@]}" >> "$out/pinch_vs_mujoco.txt"
fi
echo "record_results.sh: wrote $(ls "$out" | tr '\n' ' ')"
