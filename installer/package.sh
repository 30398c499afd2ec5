#!/usr/bin/env bash
# Builds the Debian package lidarmap_VERSION_ARCH.deb (CPack) in ${LIDARMAP_BUILD_DIR:-build}
# and prints its path. Install it with:  apt install ./build/lidarmap_*.deb
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${LIDARMAP_BUILD_DIR:-$here/build}
"$here/installer/deps.sh" run >&2
if [ ! -f "$build/CMakeCache.txt" ]; then
  generator=()
  command -v ninja >/dev/null && generator=(-G Ninja)
  cmake -S "$here" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DPython3_EXECUTABLE=/usr/bin/python3 >&2
fi
# Only what the package holds (not the tests): the two programs, the icons and the demo data.
cmake --build "$build" -j "${LIDARMAP_JOBS:-2}" --target lidarmap lidarmap-cli lidarmap_resources >&2
cd "$build"
rm -f lidarmap_*.deb
cpack -G DEB >&2
deb=$(ls -1 "$build"/lidarmap_*.deb 2>/dev/null | head -n 1)
if [ -z "$deb" ]; then
  echo "package.sh: cpack made no lidarmap_*.deb in $build" >&2
  exit 1
fi
echo "$deb"
