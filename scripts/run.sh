#!/usr/bin/env bash
# Sets everything up (scripts/setup.sh), then runs the main job: `graspsim run`, by default the
# paper's demo (the left hand pinches a sphere, lifts it 10 cm, holds it 2 s, puts it down, then a
# cube), writing out/forces.csv and out/summary.json. Arguments go to `graspsim run`
# (e.g. --side right, a scene file, --out DIR).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
# the program alone, configured as scripts/test.sh configures build/ (warnings as errors): the
# test command then builds only the tests and benchmarks on top of this build
GRASPSIM_TARGETS=graspsim "$here/scripts/setup.sh" "$here/build" -DGRASPSIM_WERROR=ON >/dev/null
exec "$here/build/scenes/graspsim" run "$@"
