#!/usr/bin/env bash
# Installs the Debian packages graspsim needs, only those missing, then configures and builds.
# Idempotent: a second run installs nothing and rebuilds incrementally.
#   scripts/setup.sh [BUILD_DIR] [extra cmake args...]
# GRASPSIM_TARGETS (space-separated) builds only those targets; unset, everything.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-"$here/build"}
[ $# -gt 0 ] && shift

packages=(
  g++ cmake ninja-build pkg-config
  libglm-dev libeigen3-dev libtinygltf-dev libstb-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libcgal-dev libgmp-dev libmpfr-dev
  libembree-dev
  libusb-1.0-0-dev libhidapi-dev umockdev libumockdev-dev
  libosmesa6-dev libpng-dev libturbojpeg0-dev libcpp-httplib-dev
  gnuplot-nox ffmpeg strace
  python3-dev pybind11-dev python3-numpy python3-pandas python3-pytest python3-distributed
  chromium
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
sudo=""; [ "$(id -u)" -ne 0 ] && sudo=sudo
# Optional, where Debian has it: MuJoCo, for graspsim bench's side-by-side comparison (bench/mujoco/).
# The package lists are refreshed before the lookup whenever anything is to be installed, so
# that neither the lookup nor the install reads stale lists.
optional=(libmujoco-dev)
for p in "${optional[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || { need_update=1; break; }
done
# (for the optional package alone, an update that fails, e.g. offline, is no error)
if [ ${#missing[@]} -gt 0 ]; then
  $sudo apt-get update -qq
elif [ -n "${need_update:-}" ]; then
  $sudo apt-get update -qq || echo "setup: apt-get update failed; looking up ${optional[*]} in the lists there are" >&2
fi
for p in "${optional[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" && continue
  candidate=$(apt-cache policy "$p" 2>/dev/null | sed -n 's/^ *Candidate: //p')
  [ -n "$candidate" ] && [ "$candidate" != "(none)" ] && missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S "$here" -B "$build" -G Ninja "$@"
# shellcheck disable=SC2086  # the targets are words
cmake --build "$build" -j "$(nproc)" ${GRASPSIM_TARGETS:+--target $GRASPSIM_TARGETS}
