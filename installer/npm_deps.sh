#!/usr/bin/env bash
# Installs the npm packages the MCAP interop tests use (Foxglove's MCAP and ROS 2 message
# libraries, a zstd and an lz4 codec) into DIR/node_modules, pinned, only when missing.
# Usage: installer/npm_deps.sh DIR. Never fails the caller: without npm or the registry the
# interop tests skip and say why.
set -uo pipefail
dir=${1:?usage: npm_deps.sh DIR}
packages=(@mcap/core@2.2.2 @mcap/nodejs@1.0.2 @foxglove/rosmsg2-serialization@3.1.0
  @foxglove/rosmsg@5.0.5 @foxglove/wasm-zstd@1.0.1 lz4js@0.2.0)
stamp="$dir/.installed-$(echo "${packages[*]}" | md5sum | cut -c1-12)"
if [ -f "$stamp" ]; then
  echo "npm_deps: the MCAP interop packages are in $dir"
  exit 0
fi
if ! command -v npm >/dev/null; then
  echo "npm_deps: npm is not installed; the MCAP interop tests will skip (apt install npm)" >&2
  exit 0
fi
mkdir -p "$dir"
if timeout 300 npm install --no-audit --no-fund --no-save --prefix "$dir" "${packages[@]}" >"$dir/npm.log" 2>&1; then
  touch "$stamp"
  echo "npm_deps: installed ${packages[*]} into $dir"
else
  echo "npm_deps: npm install failed (registry unreachable?); the MCAP interop tests will skip. See $dir/npm.log" >&2
fi
exit 0
