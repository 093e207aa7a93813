#!/usr/bin/env bash
# sim's step on several revisions side by side in one process: each revision's sim/ is compiled
# in its own namespace with bench/sim/side_by_side.cpp, all are linked into one Google Benchmark
# program, and the runs are interleaved at random, so a busy machine slows every side alike.
# The scenes and the timing are this tree's tests/sim/sim_scenes.hpp and bench/sim/step_timing.hpp
# (public API only) on every side.
# Usage: bench/sim/side_by_side.sh OUT.csv NAME=REVISION... [-- BENCHMARK_FLAGS...]
#   e.g. bench/sim/side_by_side.sh /tmp/sbs.csv main=f90629f after=HEAD -- --benchmark_repetitions=5
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: side_by_side.sh OUT.csv NAME=REVISION... [-- BENCHMARK_FLAGS...]" >&2; exit 2; }
out=$1; shift
here=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cxx="g++"; command -v ccache >/dev/null && cxx="ccache g++"
flags=(-std=c++20 -O3 -DNDEBUG -ffp-contract=off -fno-fast-math)
objects=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  name=${1%%=*}; rev=${1#*=}; shift
  [[ "$name" =~ ^[a-z_][a-z0-9_]*$ ]] || { echo "side_by_side.sh: '$name' is not a lower-case identifier" >&2; exit 2; }
  mkdir -p "$work/$name"
  git -C "$here" archive "$rev" sim | tar -x -C "$work/$name"
  mkdir -p "$work/$name/tests/sim" "$work/$name/bench/sim"
  cp "$here/tests/sim/sim_scenes.hpp" "$work/$name/tests/sim/"
  cp "$here/bench/sim/step_timing.hpp" "$work/$name/bench/sim/"
  for f in "$work/$name"/sim/*.cpp "$here/bench/sim/side_by_side.cpp"; do
    o="$work/$name/$(basename "$f" .cpp).o"
    $cxx "${flags[@]}" "-Dgraspsim=graspsim_$name" "-DSIDE=$name" -I"$work/$name" -c "$f" -o "$o"
    objects+=("$o")
  done
done
[ "${1:-}" = "--" ] && shift
g++ -o "$work/side_by_side" "${objects[@]}" -lbenchmark_main -lbenchmark -lpthread -lgmp -lmpfr
"$work/side_by_side" --benchmark_enable_random_interleaving=true --benchmark_out="$out" --benchmark_out_format=csv "$@"
