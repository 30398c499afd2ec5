#!/usr/bin/env bash
# Installs what is missing (build + test packages: Xvfb, clang/libFuzzer), builds, and runs the
# whole CTest suite. GUI tests start their own Xvfb; no display is needed.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${LIDARMAP_BUILD_DIR:-$here/build}
"$here/installer/deps.sh" test
"$here/installer/build.sh"
# npm packages for the MCAP interop tests (Foxglove's libraries), into the build tree.
"$here/installer/npm_deps.sh" "$build/npm"
cd "$build"
ctest --output-on-failure -j "${LIDARMAP_TEST_JOBS:-2}" --timeout 900
