#!/usr/bin/env bash
# Builds one libFuzzer harness with clang (-fsanitize=fuzzer,address,undefined) in build-fuzz/
# and runs it for SECONDS, starting from its committed corpus (tests/fuzz/corpus/TARGET/).
# New inputs go to build-fuzz/corpus/TARGET/, crashes to build-fuzz/artifacts/TARGET/; commit a
# crash into the corpus (it then replays in CTest) with the fix.
#   scripts/fuzz.sh TARGET SECONDS     TARGET: session_log trajectory_json trajectory_csv gravity scene gltf glove_line
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
targets="session_log trajectory_json trajectory_csv gravity scene gltf glove_line"
if [ $# -ne 2 ] || ! [[ " $targets " == *" $1 "* ]] || ! [[ "$2" =~ ^[0-9]+$ ]] || [ "$2" -lt 1 ]; then
  echo "usage: scripts/fuzz.sh TARGET SECONDS (TARGET one of: $targets; SECONDS a whole number >= 1)" >&2
  exit 2
fi
target=$1 seconds=$2
if ! command -v clang++ >/dev/null; then
  echo "fuzz: clang++ not found: apt-get install clang (libFuzzer comes with it)" >&2
  exit 2
fi
build="$here/build-fuzz"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DGRASPSIM_SANITIZE=address,undefined -DGRASPSIM_FUZZ=ON -DGRASPSIM_BENCHMARKS=OFF \
  -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link "${launcher[@]}" >/dev/null
cmake --build "$build" -j "$(nproc)" -t "fuzz_$target"
corpus="$build/corpus/$target" artifacts="$build/artifacts/$target"
mkdir -p "$corpus" "$artifacts"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:halt_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# -rss_limit_mb: the readers' own limits keep a run far below it; a leak or a blow-up is a bug
exec "$build/tests/fuzz/fuzz_$target" "$corpus" "$here/tests/fuzz/corpus/$target" \
  -max_total_time="$seconds" -print_final_stats=1 -rss_limit_mb=2048 -max_len=65536 \
  -artifact_prefix="$artifacts/"
