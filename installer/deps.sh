#!/usr/bin/env bash
# Installs the Debian packages LidarMap Workstation needs, only those that are missing.
# Usage: installer/deps.sh [run|test]   (test adds what the test suite needs: Xvfb, clang's libFuzzer)
set -euo pipefail

mode=${1:-run}

# Build and run: compiler, Qt 5.15 (not Qt 6: Debian's VTK and PCL are built against Qt 5),
# the engine's libraries, and the ROS 1 bag libraries used for recordings.
packages=(
  cmake ninja-build g++ pkg-config ccache
  qtbase5-dev libqt5charts5-dev libqt5svg5-dev libqt5opengl5-dev
  libvtk9-dev libvtk9-qt-dev libpcl-dev
  libeigen3-dev libyaml-cpp-dev libopencv-dev
  libgtest-dev libbenchmark-dev
  librosbag-storage-dev libsensor-msgs-dev libnav-msgs-dev libstd-msgs-dev libgeometry-msgs-dev
  libzstd-dev liblz4-dev libsqlite3-dev zlib1g-dev
  dpkg-dev fakeroot file desktop-file-utils
)
if [ "$mode" = test ]; then
  packages+=(xvfb xauth libgl1-mesa-dri x11-apps imagemagick clang libclang-rt-14-dev python3-rosbag python3-sensor-msgs)
  # Node.js and npm for the MCAP interop tests (Foxglove's libraries), unless a Node.js is
  # already there (NodeSource's nodejs brings its own npm and conflicts with Debian's package).
  if ! command -v node >/dev/null || ! command -v npm >/dev/null; then packages+=(nodejs npm); fi
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "deps: installing ${#missing[@]} missing packages: ${missing[*]}"
SUDO=
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null; then SUDO=sudo; else
    echo "deps: not root and no sudo; install these packages first: ${missing[*]}" >&2; exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "deps: done"
