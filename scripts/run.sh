#!/usr/bin/env bash
# Sets everything up (scripts/setup.sh), then runs the main job: the hand demo, tracking a pinch.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/setup.sh" "$here/build" >/dev/null
exec "$here/build/scenes/graspsim" hand track --side right --synergies 2 \
  --thumb -0.05675,0.05659,-0.09286 --index -0.03637,0.08630,-0.06594 --ticks 500 "$@"
