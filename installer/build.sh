#!/usr/bin/env bash
# Configures and builds LidarMap Workstation (Release) into ${LIDARMAP_BUILD_DIR:-build}.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${LIDARMAP_BUILD_DIR:-$here/build}
jobs=${LIDARMAP_JOBS:-2}
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ ! -f "$build/CMakeCache.txt" ]; then
  # /usr/bin/python3 has Debian's ROS Python modules; another python3 first on PATH may not.
  cmake -S "$here" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DPython3_EXECUTABLE=/usr/bin/python3 "$@"
fi
cmake --build "$build" -j "$jobs"
