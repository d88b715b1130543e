#!/usr/bin/env bash
# cmake --install into a fresh prefix, then what a user of the install does (docs/packaging.md):
#
#   tests/package/install_and_downstream.sh BUILD_DIR SOURCE_DIR IN_TREE_EXAMPLE PROJECT_VERSION
#
# - the installed twip runs and prints the build tree's version; its report uses the installed
#   helper scripts (share/twip/scripts), not the source tree's;
# - the installed Python module imports from the prefix and has the same __version__;
# - examples/cmake (find_package(twip), twip::twip) configures and builds against the prefix
#   and prints exactly what the in-tree build of the same source prints;
# - the same source built with `pkg-config --cflags --libs --static twip` prints it too.
# Exit 0: all of it; 1: a failure (what differed is printed).
set -uo pipefail
. "$(dirname "$0")/tiny_study.sh"
build=$(realpath "$1")
src=$(realpath "$2")
in_tree_example=$(realpath "$3")
project_version=$4
fail() { echo "twip install test: FAILED: $*"; exit 1; }
log() { echo "twip install test: [$(date +%T)] $*"; }
work=$(mktemp -d /tmp/twip-install.XXXXXX)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix

cmake --install "$build" --prefix "$prefix" >"$work/install.log" 2>&1 || { cat "$work/install.log"; fail "cmake --install"; }
for f in bin/twip lib/libtwip.a include/twip/version.hpp include/twip/sim/simulate.hpp \
         lib/cmake/twip/twipConfig.cmake lib/cmake/twip/twipConfigVersion.cmake \
         lib/cmake/twip/twipTargets.cmake lib/pkgconfig/twip.pc share/twip/scripts/plot_results.py \
         share/doc/twip/LICENSE; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done
log "installed $(find "$prefix" -type f | wc -l) files into $prefix"

# ---------------------------------------------------------------- the command and its version
want=$("$build/twip" --version) || fail "build tree twip --version"
got=$("$prefix/bin/twip" --version) || fail "installed twip --version"
[ "$got" = "$want" ] || fail "installed twip --version '$got', build tree '$want'"
log "installed: $got"

# The installed report scripts are the ones used: a marker line in the installed copy only.
# (plot_results.py OUT_DIR: the marker goes into OUT_DIR.)
sed -i "1a import os as _o, sys as _s; open(_o.path.join(_s.argv[1], 'installed_scripts_used'), 'w').close()" \
  "$prefix/share/twip/scripts/plot_results.py"
write_tiny_study "$work/tiny.yaml" "$src"
(cd "$work" && "$prefix/bin/twip" run tiny.yaml -o out --quiet) || fail "installed twip run"
[ -e "$work/out/installed_scripts_used" ] || fail "the installed twip ran the source tree's plot script"
[ -s "$work/out/report.md" ] || fail "no report.md from the installed twip"
log "installed twip run: report written with the installed helper scripts"

# ---------------------------------------------------------------- the installed Python module
pydir=$(cd "$prefix" && ls -d lib/python3*/dist-packages 2>/dev/null | head -n 1)
if [ -n "$pydir" ]; then
  pyversion=$(cd "$work" && PYTHONPATH="$prefix/$pydir" /usr/bin/python3 -c \
    "import twip, os; assert twip.__file__.startswith('$prefix'), twip.__file__; print(twip.__version__)") ||
    fail "import twip from $prefix/$pydir"
  [ "twip $pyversion" = "$want" ] || fail "installed twip.__version__ '$pyversion', twip --version '$want'"
  log "installed Python module: twip.__version__ $pyversion"
fi

# ---------------------------------------------------------------- downstream CMake project
"$in_tree_example" >"$work/in_tree.txt" || fail "in-tree example"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$src/examples/cmake" -B "$work/example" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" "${launcher[@]}" >"$work/example.log" 2>&1 ||
  { cat "$work/example.log"; fail "configure examples/cmake against the install"; }
grep "twip $project_version" "$work/example.log" || fail "find_package(twip) found no version $project_version"
cmake --build "$work/example" >>"$work/example.log" 2>&1 || { cat "$work/example.log"; fail "build examples/cmake"; }
"$work/example/balance" >"$work/downstream.txt" || fail "downstream example exit $?"
cat "$work/downstream.txt"
diff "$work/in_tree.txt" "$work/downstream.txt" || fail "the downstream build's runs differ from the in-tree build's"
log "examples/cmake against the install: identical to the in-tree build"

# ---------------------------------------------------------------- pkg-config
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
[ "$(pkg-config --modversion twip)" = "$project_version" ] || fail "pkg-config --modversion twip"
# shellcheck disable=SC2046
${CXX:-c++} -O3 -DNDEBUG -o "$work/balance_pc" "$src/examples/cmake/balance.cpp" $(pkg-config --cflags --libs --static twip) ||
  fail "build examples/cmake/balance.cpp with pkg-config --static twip"
"$work/balance_pc" >"$work/pkgconfig.txt" || fail "pkg-config build exit $?"
diff "$work/in_tree.txt" "$work/pkgconfig.txt" || fail "the pkg-config build's runs differ from the in-tree build's"
log "pkg-config --static twip: builds and prints the same"
# The identification functions (Ceres, glog) link from the flags alone too: a program that
# fits a key refers to twip::identify, which the static link pulls in with its solver.
cat >"$work/identify_pc.cpp" <<'CPP'
#include <iostream>
#include "twip/identification/identify.hpp"
int main(int argc, char**) {
  if (argc > 99) (void)twip::identify({}, {});  // never run, but linked
  std::cout << 1 << "\n";
}
CPP
# shellcheck disable=SC2046
${CXX:-c++} -O1 -o "$work/identify_pc" "$work/identify_pc.cpp" $(pkg-config --cflags --libs --static twip) ||
  fail "build a program calling twip::identify with pkg-config --static twip"
[ "$("$work/identify_pc")" = "1" ] || fail "the twip::identify program did not run"
log "pkg-config --static twip: twip::identify links (Ceres, glog)"
