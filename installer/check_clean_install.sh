#!/usr/bin/env bash
# Installs the Debian package on a clean Debian 12 (bookworm) root and runs what it installed.
# The root is made by mmdebstrap --variant=minbase from the machine's apt mirror (nothing of this
# machine's libraries in it), so `apt-get install ./lidarmap_*.deb` must pull every runtime
# dependency from the mirror: if the package's Depends line misses one, this fails.
# In the root, as an ordinary user: lidarmap-cli --help, lidarmap-cli map on the installed demo
# recording, and the window (built-in emulator, and the demo replay) under xvfb-run with
# --screenshot. xvfb and xauth are installed in a separate step: they are test tools, not
# dependencies. Last, apt-get remove lidarmap must remove every file the package installed.
#
# Opt-in, not part of installer/test.sh or the default ctest run: it needs root (or sudo), mount,
# and the mirror, and takes minutes (6-7 min the first time, 2-3 of them making the root; then
# 3-4 min).
#
#   installer/check_clean_install.sh [--deb FILE] [--cache DIR] [--out DIR] [--keep]
#     --deb FILE   the package to check (default: made now by installer/package.sh in
#                  ${LIDARMAP_BUILD_DIR:-build}, so that it holds the current build)
#     --cache DIR  where the clean root's tarball is kept for the next run
#                  (default /var/cache/lidarmap-clean-root; delete it to make a new root)
#     --out DIR    where the screenshots and the log go (default build/clean-install)
#     --keep       keep the root after the run (its path is printed), for a look inside
# Environment: LIDARMAP_CLEAN_SOURCES = an apt .sources/.list file for the root (default: this
# machine's /etc/apt/sources.list.d/debian.sources, else http://deb.debian.org/debian bookworm).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
deb="" cache=/var/cache/lidarmap-clean-root out=${LIDARMAP_BUILD_DIR:-$here/build}/clean-install keep=0
while [ $# -gt 0 ]; do
  case $1 in
    --deb) deb=${2:?--deb needs a file}; shift 2 ;;
    --cache) cache=${2:?--cache needs a directory}; shift 2 ;;
    --out) out=${2:?--out needs a directory}; shift 2 ;;
    --keep) keep=1; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "check_clean_install: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done

step() { echo "check_clean_install: $*"; }
fail() { echo "check_clean_install: FAIL: $*" >&2; exit 1; }

# The package is made (or checked) as the calling user, before sudo.
if [ -z "$deb" ]; then
  step "making the package with installer/package.sh"
  deb=$("$here/installer/package.sh") || fail "installer/package.sh failed"
fi
[ -f "$deb" ] || fail "no package $deb"
deb=$(cd "$(dirname "$deb")" && pwd)/$(basename "$deb")
[ "$(dpkg-deb -f "$deb" Package)" = lidarmap ] || fail "$deb is not the lidarmap package"

if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || fail "needs root (chroot, mount) and sudo is not installed"
  step "not root: running again with sudo"
  args=(--deb "$deb" --cache "$cache" --out "$out")
  [ "$keep" = 1 ] && args+=(--keep)
  exec sudo --preserve-env=LIDARMAP_CLEAN_SOURCES "$0" "${args[@]}"
fi
mkdir -p "$out" "$cache"
out=$(cd "$out" && pwd)
log=$out/clean_install.log
: >"$log"

if ! command -v mmdebstrap >/dev/null; then
  step "installing mmdebstrap (apt-get install mmdebstrap) on this machine"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q mmdebstrap >>"$log" 2>&1 \
    || fail "cannot install mmdebstrap (see $log)"
fi
sources=${LIDARMAP_CLEAN_SOURCES:-}
if [ -z "$sources" ] && [ -f /etc/apt/sources.list.d/debian.sources ]; then
  sources=/etc/apt/sources.list.d/debian.sources
fi

# The clean root: a minbase bookworm tarball, made once (written to a temporary name, then moved).
tarball=$cache/bookworm-minbase.tar
if [ ! -s "$tarball" ]; then
  step "making a clean Debian 12 root (mmdebstrap --variant=minbase bookworm${sources:+, sources $sources}) into $tarball"
  start=$(date +%s)
  mirror=(http://deb.debian.org/debian)
  [ -n "$sources" ] && mirror=("$sources")
  rm -f "$tarball.tmp"
  mmdebstrap --variant=minbase --mode=root --format=tar bookworm "$tarball.tmp" "${mirror[@]}" \
    >>"$log" 2>&1 || { tail -20 "$log" >&2; fail "mmdebstrap failed (is the mirror reachable? see $log)"; }
  mv "$tarball.tmp" "$tarball"
  step "root tarball made in $(( $(date +%s) - start )) s"
else
  step "clean root from the cached $tarball (delete it for a new one)"
fi

root=$(mktemp -d "${TMPDIR:-/tmp}/lidarmap-clean-root.XXXXXX")
mounts=()
cleanup() {
  local rc=$? m i
  for (( i=${#mounts[@]}-1; i>=0; i-- )); do
    m=${mounts[i]}
    umount "$m" 2>/dev/null || umount -l "$m" 2>/dev/null || echo "check_clean_install: cannot unmount $m" >&2
  done
  if [ "$keep" = 1 ]; then
    echo "check_clean_install: the root is kept in $root (delete it with rm -rf --one-file-system $root)"
  elif findmnt -rn -o TARGET | grep -q "^$root"; then
    echo "check_clean_install: $root still has mounts; not deleting it" >&2
  else
    rm -rf --one-file-system "$root"
  fi
  exit $rc
}
trap cleanup EXIT
trap 'echo "check_clean_install: FAIL: a command failed at line $LINENO (see $log)" >&2' ERR
trap 'exit 130' INT TERM

tar -xpf "$tarball" --numeric-owner -C "$root"
mnt() { mount "$@"; mounts+=("${@: -1}"); }
mnt -t proc proc "$root/proc"
mnt -t sysfs sysfs "$root/sys"
mnt -t devpts -o newinstance,ptmxmode=0666 devpts "$root/dev/pts"
mnt -t tmpfs -o mode=1777 tmpfs "$root/dev/shm"
mnt -t tmpfs -o mode=1777 tmpfs "$root/tmp"
cp -L /etc/resolv.conf "$root/etc/resolv.conf"
in_root() { chroot "$root" /usr/bin/env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root \
  LANG=C.UTF-8 DEBIAN_FRONTEND=noninteractive "$@"; }
# The tests run as an ordinary user with an empty home, from the installed files only.
in_user() { chroot --userspec=tester:tester "$root" /usr/bin/env -i PATH=/usr/bin:/bin \
  HOME=/home/tester LANG=C.UTF-8 XDG_RUNTIME_DIR=/tmp/run-tester "$@"; }

installed() { in_root dpkg-query -W -f='${db:Status-Abbrev} ${Package}\n' | awk '$1 == "ii" {print $2}' | sort; }
# The root's size without apt's cache of downloaded packages.
root_mb() { du -sm --one-file-system --exclude="$root/var/cache/apt/archives" "$root" | cut -f1; }
size0=$(root_mb)
pkgs0=$(installed)
step "clean root: $(wc -l <<<"$pkgs0") packages, $size0 MB, $(in_root cat /etc/debian_version | sed 's/^/Debian /')"
in_root ldconfig -p | grep -q libQt5 && fail "the clean root already has Qt 5"

cp "$deb" "$root/tmp/" && chmod 644 "$root/tmp/$(basename "$deb")"
step "apt-get update"
in_root apt-get update -q >>"$log" 2>&1 || { tail -20 "$log" >&2; fail "apt-get update in the root failed (see $log)"; }

# What a user's `apt install ./lidarmap_*.deb` would install with Recommends, counted (simulated);
# the real install takes Depends only, which must be enough.
with_rec=$(in_root apt-get install -s "/tmp/$(basename "$deb")" 2>>"$log" | grep -c '^Inst ' || true)
step "apt-get install --no-install-recommends ./$(basename "$deb") ($(du -h "$deb" | cut -f1), Installed-Size $(( $(dpkg-deb -f "$deb" Installed-Size) / 1024 )) MB)"
start=$(date +%s)
in_root apt-get install -y -q --no-install-recommends "/tmp/$(basename "$deb")" >"$out/install.txt" 2>&1 \
  || { cat "$out/install.txt" >>"$log"; tail -30 "$out/install.txt" >&2; fail "apt-get install of the package failed: its Depends are wrong or the mirror lacks them (see $log)"; }
install_s=$(( $(date +%s) - start ))
cat "$out/install.txt" >>"$log"
download=$(sed -n 's/^Need to get \(.*\) of archives\./\1/p' "$out/install.txt")
rm -f "$out/install.txt"
pkgs1=$(installed)
pulled=$(comm -13 <(echo "$pkgs0") <(echo "$pkgs1") | grep -vx lidarmap | wc -l)
size1=$(root_mb)
[ "$(in_root dpkg-query -W -f='${Status}' lidarmap)" = "install ok installed" ] || fail "lidarmap is not installed"
step "installed in $install_s s: lidarmap and $pulled dependencies from the mirror ($with_rec packages with Recommends), download $download; root $size0 -> $size1 MB"

# Every library of the installed programs is found (an empty Depends entry would show here).
for f in /usr/bin/lidarmap /usr/bin/lidarmap-cli; do
  missing=$(in_root ldd "$f" | grep 'not found' || true)
  [ -z "$missing" ] || fail "$f lacks libraries in the clean root: $missing"
done
step "ldd: every library of lidarmap and lidarmap-cli is found"

in_root useradd -m -s /bin/sh tester
mkdir -p "$root/tmp/run-tester" && chroot "$root" chown tester:tester /tmp/run-tester && chmod 700 "$root/tmp/run-tester"
in_user /usr/bin/lidarmap-cli --help >"$out/cli_help.txt" 2>&1 || { cat "$out/cli_help.txt" >&2; fail "lidarmap-cli --help failed"; }
grep -q '\bmap\b' "$out/cli_help.txt" || fail "lidarmap-cli --help does not list map"
version=$(in_user /usr/bin/lidarmap --version) || fail "lidarmap --version failed"
step "lidarmap-cli --help: ok; $version"

demo=/usr/share/lidarmap/demo
in_user /usr/bin/lidarmap-cli info $demo/lab.bag >"$out/cli_info.txt" 2>&1 || { cat "$out/cli_info.txt" >&2; fail "lidarmap-cli info on the demo recording failed"; }
in_user /usr/bin/lidarmap-cli map --input $demo/lab.bag --map /home/tester/lab_map.yaml >"$out/cli_map.txt" 2>&1 \
  || { cat "$out/cli_map.txt" >&2; fail "lidarmap-cli map on the demo recording failed"; }
home=$root/home/tester
[ -s "$home/lab_map.yaml" ] && [ -s "$home/lab_map.pgm" ] || fail "lidarmap-cli map wrote no lab_map.yaml/.pgm"
grep -q '^image: *lab_map.pgm' "$home/lab_map.yaml" || fail "lab_map.yaml does not name lab_map.pgm"
res_new=$(sed -n 's/^resolution: *//p' "$home/lab_map.yaml")
res_pkg=$(sed -n 's/^resolution: *//p' "$root$demo/lab_map.yaml")
[ "$res_new" = "$res_pkg" ] || fail "resolution $res_new differs from the packaged demo map's $res_pkg"
# The packaged demo map was made at build time by the same command on the same recording.
pgm_size() { head -c 200 "$1" | tr -d '\000' | grep -av '^#' | sed -n 2p | tr ' ' x; }
if cmp -s "$home/lab_map.pgm" "$root$demo/lab_map.pgm"; then same="identical to the packaged demo map"
else same="not byte-identical to the packaged demo map ($(pgm_size "$root$demo/lab_map.pgm") cells)"; fi
step "lidarmap-cli map demo/lab.bag: $(pgm_size "$home/lab_map.pgm") cells at $res_new m, $same"

step "installing the test tools xvfb and xauth (not dependencies of the package)"
in_root apt-get install -y -q --no-install-recommends xvfb xauth >>"$log" 2>&1 || { tail -20 "$log" >&2; fail "cannot install xvfb (see $log)"; }
# The root's X server shares this machine's abstract socket names (@/tmp/.X11-unix/XN) but not its
# /tmp, so xvfb-run -a in the root cannot see which displays are in use here: take a free one.
display=150
while [ -e "/tmp/.X$display-lock" ] || grep -q "@/tmp/.X11-unix/X$display\b" /proc/net/unix; do
  display=$((display + 1))
done
for run in emulator demo; do
  args=()
  [ $run = demo ] && args=(--open $demo/lab.bag --speed 4)
  shot=$out/clean_$run.png
  rm -f "$shot" "$home/shot.png"
  if ! timeout 90 chroot --userspec=tester:tester "$root" /usr/bin/env -i PATH=/usr/bin:/bin \
      HOME=/home/tester LANG=C.UTF-8 XDG_RUNTIME_DIR=/tmp/run-tester \
      xvfb-run -a -n "$display" -s "-screen 0 1600x1000x24" /usr/bin/lidarmap "${args[@]}" \
      --screenshot /home/tester/shot.png --after 5 >"$out/gui_$run.txt" 2>&1; then
    cat "$out/gui_$run.txt" >&2; fail "lidarmap ($run) under xvfb-run in the clean root failed"
  fi
  [ -s "$home/shot.png" ] || fail "lidarmap ($run) saved no screenshot"
  cp "$home/shot.png" "$shot"
  file -b "$shot" | grep -q 'PNG image data' || fail "$shot is not a PNG"
  step "lidarmap ($run) started in the clean root: $shot ($(file -b "$shot" | cut -d, -f2 | xargs))"
done

files=$(in_root dpkg-query -L lidarmap | while read -r p; do if [ -f "$root$p" ]; then echo "$p"; fi; done)
nfiles=$(wc -l <<<"$files")
in_root apt-get remove -y -q lidarmap >>"$log" 2>&1 || { tail -20 "$log" >&2; fail "apt-get remove lidarmap failed"; }
status=$(in_root dpkg-query -W -f='${db:Status-Abbrev}' lidarmap 2>/dev/null || echo "un")
case $status in un*|rc*) ;; *) fail "after apt-get remove lidarmap its status is '$status'" ;; esac
left=$(while read -r p; do if [ -e "$root$p" ]; then echo "$p"; fi; done <<<"$files")
[ -z "$left" ] || fail "apt-get remove left $(wc -l <<<"$left") files, e.g. $(head -1 <<<"$left")"
[ ! -e "$root/usr/share/lidarmap" ] || fail "apt-get remove left /usr/share/lidarmap"
step "apt-get remove lidarmap: all $nfiles files it installed are gone (status '$status')"
# Removing the test tools too, autoremove must take every pulled-in package back.
in_root apt-get remove -y -q xvfb xauth >>"$log" 2>&1 || fail "apt-get remove xvfb xauth failed"
# (apt keeps by default what an installed package only Recommends or Suggests, e.g. apt's
# "Suggests: gnupg": those two options make autoremove take back everything that came in.)
in_root apt-get autoremove -y -q -o APT::AutoRemove::RecommendsImportant=false \
  -o APT::AutoRemove::SuggestsImportant=false >>"$log" 2>&1 || fail "apt-get autoremove failed"
pkgs2=$(installed)
[ "$pkgs2" = "$pkgs0" ] || fail "after remove + autoremove the root differs from the clean one: $(diff <(echo "$pkgs0") <(echo "$pkgs2") | grep '^[<>]' | head -5 | tr '\n' ' ')"
step "apt-get autoremove: the root has exactly its $(wc -l <<<"$pkgs0") clean packages again"
step "ok (log: $log)"
