#!/usr/bin/env bash
# cpack -G DEB (docs/packaging.md): the packages twip and libtwip-dev, checked as a clean
# Debian would see them, without changing this machine:
#
#   tests/package/deb.sh BUILD_DIR
#
# - dpkg-deb metadata: package names, the version = twip --version's, Depends naming the
#   shared libraries (dpkg-shlibdeps) and python3-numpy;
# - as root, `apt-get install --simulate ./twip_*.deb ./libtwip-dev_*.deb` resolves every
#   dependency from this machine's Debian archive and status (apt's own check, nothing
#   installed);
# - `dpkg --root=DIR --force-not-root --force-depends -i` unpacks both into an empty dpkg
#   database; DIR/usr/bin/twip --version runs and prints the build's version, the packaged
#   Python module imports, and find_package(twip) works against DIR/usr.
# Exit 0 / 1; 77 when cpack, dpkg or dpkg-shlibdeps is missing.
set -uo pipefail
build=$(realpath "$1")
fail() { echo "twip deb test: FAILED: $*"; exit 1; }
log() { echo "twip deb test: [$(date +%T)] $*"; }
for program in cpack dpkg dpkg-deb dpkg-shlibdeps; do
  command -v "$program" >/dev/null || { echo "SKIPPED: $program missing (dpkg-dev)"; exit 77; }
done
work=$(mktemp -d /tmp/twip-deb.XXXXXX)
trap 'rm -rf "$work"' EXIT
want=$("$build/twip" --version) || fail "build tree twip --version"
version=${want#twip }

(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/out") >"$work/cpack.log" 2>&1 ||
  { tail -n 30 "$work/cpack.log"; fail "cpack -G DEB"; }
deb=$(ls "$work"/out/twip_*.deb) || fail "no twip_*.deb"
dev=$(ls "$work"/out/libtwip-dev_*.deb) || fail "no libtwip-dev_*.deb"
log "cpack: $(basename "$deb") $(basename "$dev")"
[ "$(dpkg-deb -f "$deb" Package)" = twip ] || fail "package name"
[ "$(dpkg-deb -f "$deb" Version)" = "$version" ] || fail "deb version $(dpkg-deb -f "$deb" Version), twip --version $version"
[ "$(dpkg-deb -f "$dev" Version)" = "$version" ] || fail "libtwip-dev version"
depends=$(dpkg-deb -f "$deb" Depends)
log "twip Depends: $depends"
log "libtwip-dev Depends: $(dpkg-deb -f "$dev" Depends)"
for need in libsimbody python3-numpy python3-matplotlib libyaml-cpp libmujoco libslicot libc6; do
  [[ $depends == *"$need"* ]] || fail "twip's Depends lack $need"
done
dpkg-deb -c "$deb" >"$work/twip.contents" && dpkg-deb -c "$dev" >"$work/dev.contents" || fail "dpkg-deb -c"
grep -q '\./usr/bin/twip$' "$work/twip.contents" || fail "no /usr/bin/twip in the package"
grep -q 'usr/share/twip/scripts/plot_results.py$' "$work/twip.contents" || fail "no helper scripts in the package"
grep -q 'usr/lib/.*cmake/twip/twipConfig.cmake$' "$work/dev.contents" || fail "no twipConfig.cmake in libtwip-dev"
grep -q 'usr/include/twip/version.hpp$' "$work/dev.contents" || fail "no headers in libtwip-dev"
grep -q 'usr/share/doc/twip/copyright$' "$work/twip.contents" || fail "no /usr/share/doc/twip/copyright"
grep -q 'usr/share/doc/libtwip-dev/copyright$' "$work/dev.contents" || fail "no libtwip-dev copyright"

if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
  apt-get install --simulate -o Debug::NoLocking=1 "$deb" "$dev" >"$work/apt.log" 2>&1 ||
    { cat "$work/apt.log"; fail "apt-get install --simulate: dependencies not satisfiable"; }
  grep -q "^Inst twip " "$work/apt.log" || grep -q "twip is already" "$work/apt.log" ||
    { cat "$work/apt.log"; fail "apt-get --simulate would not install twip"; }
  log "apt-get install --simulate ./twip_*.deb ./libtwip-dev_*.deb: every dependency resolvable"
else
  log "not root: apt-get --simulate skipped (the dpkg --root install below still runs)"
fi

root=$work/root
mkdir -p "$root/var/lib/dpkg/updates" "$root/var/lib/dpkg/info"
touch "$root/var/lib/dpkg/status"
dpkg --root="$root" --force-not-root --force-depends --force-script-chrootless --log=/dev/null \
  -i "$deb" "$dev" >"$work/dpkg.log" 2>&1 || { cat "$work/dpkg.log"; fail "dpkg --root -i"; }
got=$("$root/usr/bin/twip" --version) || fail "packaged twip --version"
[ "$got" = "$want" ] || fail "packaged twip --version '$got', build '$want'"
log "dpkg --root install: $root/usr/bin/twip --version: $got"
pydir=$(ls -d "$root"/usr/lib/python3*/dist-packages | head -n 1)
(cd "$work" && PYTHONPATH="$pydir" /usr/bin/python3 -c "import twip; assert 'twip ' + twip.__version__ == '$want'") ||
  fail "the packaged Python module"
mkdir -p "$work/consumer"
cat >"$work/consumer/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.20)
project(consumer LANGUAGES CXX)
find_package(twip REQUIRED)
get_target_property(inc twip::twip INTERFACE_INCLUDE_DIRECTORIES)
message(STATUS "twip::twip includes ${inc}")
CM
cmake -S "$work/consumer" -B "$work/consumer/build" -DCMAKE_PREFIX_PATH="$root/usr" >"$work/consumer.log" 2>&1 ||
  { cat "$work/consumer.log"; fail "find_package(twip) in the packaged tree"; }
grep -q "includes $root/usr/include" "$work/consumer.log" || { cat "$work/consumer.log"; fail "twip::twip does not point into the package"; }
log "packaged python module imports; find_package(twip) resolves into the package"
