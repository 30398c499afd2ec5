#!/usr/bin/env bash
# Builds the Debian package from BUILD_DIR (cpack -G DEB into a temporary directory), checks
# what it holds, extracts it with dpkg-deb -x (nothing is installed on this machine) and runs the
# extracted programs: lidarmap-cli --help / simulate / rmse on the packaged demo data, and the
# window under xvfb-run with --screenshot. Run by CTest (label package); by hand:
#   installer/check_package.sh build [SCREENSHOT_DIR]
set -euo pipefail
build=$(cd "${1:?usage: check_package.sh BUILD_DIR [SCREENSHOT_DIR]}" && pwd)
shots=${2:-$build}
tmp=$(mktemp -d "${TMPDIR:-/tmp}/lidarmap-pkg.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "check_package: FAIL: $*" >&2; exit 1; }
step() { echo "check_package: $*"; }

step "cpack -G DEB (into $tmp/out)"
(cd "$build" && cpack -G DEB -B "$tmp/out" >"$tmp/cpack.log" 2>&1) || { cat "$tmp/cpack.log" >&2; fail "cpack failed"; }
debs=("$tmp"/out/lidarmap_*.deb)
[ -f "${debs[0]}" ] || fail "cpack made no lidarmap_*.deb"
deb=${debs[0]}
step "package $(basename "$deb"), $(du -h "$deb" | cut -f1)"

# Control fields: the name, and a Depends line computed from the binaries' libraries.
[ "$(dpkg-deb -f "$deb" Package)" = lidarmap ] || fail "Package is not lidarmap"
depends=$(dpkg-deb -f "$deb" Depends)
step "Depends: $depends"
for lib in libqt5widgets5 libqt5gui5 libqt5core5a libyaml-cpp0.7 libstdc++6 libc6; do
  grep -q "$lib" <<<"$depends" || fail "Depends lacks $lib (shlibdeps did not run?)"
done
grep -Eq 'librosbag-storage|libroslz4|librostime' <<<"$depends" || fail "Depends lacks the ROS bag libraries"
grep -Eq 'libopencv-(core|imgproc|imgcodecs)' <<<"$depends" || fail "Depends lacks OpenCV"

dpkg-deb -x "$deb" "$tmp/root"
root=$tmp/root
dpkg-deb -c "$deb" | awk '{print $6}' >"$tmp/contents"
step "$(wc -l <"$tmp/contents") entries"
for f in usr/bin/lidarmap usr/bin/lidarmap-cli; do
  [ -x "$root/$f" ] || fail "$f missing or not executable"
  file -b "$root/$f" | grep -q 'ELF 64-bit' || fail "$f is not an ELF executable"
done
# Nothing under /usr/local, no build or source paths, no test programs in the package.
if grep -Ev '^\./(usr/(bin|share)(/.*)?|usr/?|)$' "$tmp/contents" | grep -q .; then
  fail "unexpected paths: $(grep -Ev '^\./(usr/(bin|share)(/.*)?|usr/?|)$' "$tmp/contents" | head -3)"
fi
[ "$(ls "$root/usr/bin" | sort | tr '\n' ' ')" = "lidarmap lidarmap-cli " ] || fail "usr/bin holds $(ls "$root/usr/bin")"
# The programs must not refer to the source or build tree (data paths, RPATHs).
src=$(cd "$(dirname "$0")/.." && pwd)
for f in "$root"/usr/bin/*; do
  if grep -a -q -F -e "$src/" -e "$build/" "$f"; then fail "$(basename "$f") refers to $src or $build"; fi
done

desktop=$root/usr/share/applications/lidarmap.desktop
[ -f "$desktop" ] || fail "no usr/share/applications/lidarmap.desktop"
if command -v desktop-file-validate >/dev/null; then
  desktop-file-validate "$desktop" || fail "desktop-file-validate rejects lidarmap.desktop"
  step "desktop-file-validate: ok"
else
  step "desktop-file-validate not installed (desktop-file-utils): skipped"
fi
exec_cmd=$(sed -n 's/^Exec=\([^ ]*\).*/\1/p' "$desktop")
[ -x "$root/usr/bin/$exec_cmd" ] || fail "Exec=$exec_cmd is not in usr/bin"
icon=$(sed -n 's/^Icon=//p' "$desktop")
svg=$root/usr/share/icons/hicolor/scalable/apps/$icon.svg
[ -f "$svg" ] || fail "no scalable icon $icon.svg"
grep -q '<svg' "$svg" || fail "$icon.svg is not an SVG"
for size in 32 48 64 128 256; do
  png=$root/usr/share/icons/hicolor/${size}x${size}/apps/$icon.png
  [ -f "$png" ] || fail "no ${size}x${size} icon"
  file -b "$png" | grep -q "PNG image data, $size x $size" || fail "$png: $(file -b "$png")"
done
step "icons: $icon.svg and PNGs 32..256 px"

demo=$root/usr/share/lidarmap/demo
for f in lab.bag wall.bag lab_map.yaml lab_map.pgm README.txt; do
  [ -s "$demo/$f" ] || fail "demo data $f missing or empty"
done

# The extracted programs, run from an empty directory with an empty home: they must not need
# the source tree or anything outside the package.
work=$tmp/work
mkdir -p "$work/home"
export HOME=$work/home XDG_CONFIG_HOME=$work/home/.config XDG_RUNTIME_DIR=$work/home/run
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
cd "$work"
cli=$root/usr/bin/lidarmap-cli
"$cli" --help >"$tmp/help.txt" || fail "lidarmap-cli --help failed"
grep -q simulate "$tmp/help.txt" || fail "lidarmap-cli --help does not list simulate"
"$root/usr/bin/lidarmap" --version | grep -q '^lidarmap [0-9]' || fail "lidarmap --version"

"$cli" simulate --world wall --duration 4 --seed 3 --systematic 0 --out "$work/wall.bag" >"$tmp/sim.txt" \
  || fail "lidarmap-cli simulate failed: $(cat "$tmp/sim.txt")"
"$cli" info "$work/wall.bag" >"$tmp/info.txt" || fail "lidarmap-cli info failed"
grep -Eq '(^|[^0-9])201([^0-9]|$)' "$tmp/info.txt" || fail "the 4 s wall recording should hold 201 scans: $(cat "$tmp/info.txt")"
"$cli" rmse --input "$work/wall.bag" --known 1.0 --mean 10 >"$tmp/rmse.txt" || fail "lidarmap-cli rmse failed"
raw=$(sed -n 's/^raw .*mean_rmse_mm=\([0-9.]*\).*/\1/p' "$tmp/rmse.txt")
mean=$(sed -n 's/^mean N=10 .*mean_rmse_mm=\([0-9.]*\).*/\1/p' "$tmp/rmse.txt")
step "simulated wall (systematic 0): raw RMSE $raw mm, mean N=10 $mean mm"
# Datasheet sigma 12 mm, no systematic error: raw about 12 mm, N=10 about 12/sqrt(10) = 3.8 mm.
awk -v r="$raw" -v m="$mean" 'BEGIN { exit !(r > 10 && r < 14 && m > 2.8 && m < 4.8) }' \
  || fail "RMSE off the datasheet: raw $raw mm, N=10 $mean mm"
"$cli" rmse --input "$demo/wall.bag" --known 1.0 >"$tmp/rmse_demo.txt" || fail "rmse on the demo wall failed"
"$cli" info "$demo/lab.bag" >/dev/null || fail "the demo lab recording does not open"

# The window under a virtual display: the built-in emulator, and the packaged demo recording.
if command -v xvfb-run >/dev/null; then
  mkdir -p "$shots"
  for run in emulator demo; do
    args=()
    [ $run = demo ] && args=(--open "$demo/lab.bag" --speed 4)
    shot=$shots/package_$run.png
    rm -f "$shot"
    timeout 60 xvfb-run -a -s "-screen 0 1600x1000x24" "$root/usr/bin/lidarmap" "${args[@]}" \
      --screenshot "$shot" --after 4 >"$tmp/gui.txt" 2>&1 || { cat "$tmp/gui.txt" >&2; fail "lidarmap ($run) under xvfb-run failed"; }
    [ -s "$shot" ] || fail "no screenshot from lidarmap ($run)"
    file -b "$shot" | grep -q 'PNG image data' || fail "$shot is not a PNG"
    step "lidarmap ($run) started, screenshot $shot ($(file -b "$shot" | cut -d, -f2 | xargs))"
  done
else
  step "xvfb-run not installed: the window was not started"
fi
step "ok"
