#!/usr/bin/env bash
# Sets everything up (scripts/setup.sh), builds, and runs the whole test suite with CTest.
#   scripts/test.sh              Release build in build/, warnings as errors
#   scripts/test.sh --sanitize   AddressSanitizer + UndefinedBehaviorSanitizer build in build-asan/
# Extra arguments after the options go to ctest (e.g. -L avatar).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if [ "${1:-}" = "--sanitize" ]; then
  shift
  # GRASPSIM_MUJOCO=OFF: this pass also builds and tests the project without MuJoCo, an optional
  # dependency (the Release pass has it where Debian does)
  "$here/scripts/setup.sh" "$here/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRASPSIM_WERROR=ON \
    -DGRASPSIM_SANITIZE=address,undefined -DGRASPSIM_BENCHMARKS=OFF -DGRASPSIM_MUJOCO=OFF
  # verify_asan_link_order=0: umockdev-wrapper LD_PRELOADs its library ahead of the ASan runtime.
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:halt_on_error=1:verify_asan_link_order=0
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export LSAN_OPTIONS=suppressions=$here/scripts/lsan.supp:print_suppressions=0
  export GRASPSIM_SANITIZED=1
  ctest --test-dir "$here/build-asan" --output-on-failure --no-tests=error -j "$(nproc)" "$@"
else
  "$here/scripts/setup.sh" "$here/build" -DGRASPSIM_WERROR=ON
  ctest --test-dir "$here/build" --output-on-failure --no-tests=error -j "$(nproc)" "$@"
fi
