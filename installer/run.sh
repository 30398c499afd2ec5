#!/usr/bin/env bash
# Quick start: installs what is missing, builds, and opens LidarMap Workstation on its built-in
# default (the LMS100 emulator streaming the simulated lab). Arguments go to the program, e.g.
#   installer/run.sh --connect 192.168.0.1:2111     (a real LMS100)
#   installer/run.sh --world corridor
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${LIDARMAP_BUILD_DIR:-$here/build}
"$here/installer/deps.sh" run
"$here/installer/build.sh"
if [ -z "${DISPLAY:-}" ] && [ -z "${WAYLAND_DISPLAY:-}" ] && [ -z "${QT_QPA_PLATFORM:-}" ]; then
  cat >&2 <<MSG
installer/run.sh: there is no display here (neither DISPLAY nor WAYLAND_DISPLAY is set), so the
window cannot open. The program is built; use it headless with lidarmap-cli, for example:

  $build/app/lidarmap-cli emulate --port 2111 &              # the built-in LMS100 emulator
  $build/app/lidarmap-cli scan --host 127.0.0.1 --count 5    # scans from it
  $build/app/lidarmap-cli --help

or run the window on a virtual display: xvfb-run -a $build/app/lidarmap
MSG
  exit 1
fi
exec "$build/app/lidarmap" "$@"
