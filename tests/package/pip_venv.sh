#!/usr/bin/env bash
# The Python package routes (docs/packaging.md), as a user runs them from the source tree:
#
#   tests/package/pip_venv.sh SOURCE_DIR BUILD_DIR
#
# - `pip install --no-build-isolation .` into a venv made with --system-site-packages (NumPy from
#   Debian) from /usr/bin/python3: `import twip` works outside the source tree without
#   PYTHONPATH, even with another python3 (pyenv) later on PATH, twip.__version__ and the
#   venv's `twip --version` equal the build tree's `twip --version`, and the venv's `twip
#   simulate` writes the build tree's bytes (the version: the sources' git describe now);
# - `python3 -m build --no-isolation --wheel`: a cp3X linux wheel holding the extension, the
#   executable and the scripts, requiring numpy, licensed BSD-3-Clause; installed into a second
#   venv (no build) it imports and runs.
# The CMake build is in SOURCE_DIR/build-pip (ccache shares build/'s objects). Exit 0 / 1;
# 77 when python3 -m venv or python3-build is missing.
set -uo pipefail
. "$(dirname "$0")/tiny_study.sh"
src=$(realpath "$1")
build=$(realpath "$2")
fail() { echo "twip pip test: FAILED: $*"; exit 1; }
log() { echo "twip pip test: [$(date +%T)] $*"; }
/usr/bin/python3 -c "import venv, ensurepip" 2>/dev/null || { echo "SKIPPED: python3-venv missing"; exit 77; }
/usr/bin/python3 -c "import build" 2>/dev/null || { echo "SKIPPED: python3-build missing"; exit 77; }
work=$(mktemp -d /tmp/twip-pip.XXXXXX)
trap 'rm -rf "$work"' EXIT
# The version pip builds: the source tree's now (cmake/twip_version.cmake), which is the build
# tree's when that was built from the same commit and changes.
cmake -DSOURCE_DIR="$src" -DFALLBACK="$(sed -n 's/^project(twip VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")" \
  -DOUTPUT="$work/version.cpp" -P "$src/cmake/twip_version.cmake" >/dev/null || fail "cmake/twip_version.cmake"
want="twip $(sed -n 's/.*return "\([^"]*\)".*/\1/p' "$work/version.cpp")"
[ "$want" = "$("$build/twip" --version)" ] ||
  echo "twip pip test: note: the build tree ($("$build/twip" --version)) is older than the sources ($want)"
export PIP_NO_INDEX=1 PIP_DISABLE_PIP_VERSION_CHECK=1 PIP_NO_CACHE_DIR=1  # offline, as CI is
unset PYTHONPATH

/usr/bin/python3 -m venv --system-site-packages "$work/venv" || fail "python3 -m venv"
"$work/venv/bin/pip" install --no-build-isolation "$src" >"$work/pip.log" 2>&1 ||
  { tail -n 40 "$work/pip.log"; fail "pip install --no-build-isolation ."; }
log "pip install: $(grep -i "successfully installed" "$work/pip.log")"

cd "$work"  # not the source tree: the installed package, not src/python/twip
# The venv first on PATH, then whatever else (a pyenv python3 here) - as after `activate`.
version=$(PATH="$work/venv/bin:$PATH" python3 -c "import twip, sys; assert twip.__file__.startswith(sys.prefix), twip.__file__; print(twip.__version__)") ||
  fail "import twip in the venv"
[ "twip $version" = "$want" ] || fail "twip.__version__ '$version', build tree '$want'"
[ "$("$work/venv/bin/twip" --version)" = "$want" ] || fail "venv twip --version: $("$work/venv/bin/twip" --version)"
"$work/venv/bin/python3" -c "import importlib.metadata as m; assert m.version('twip') == '$version', m.version('twip')" ||
  fail "the package metadata's version is not twip.__version__"
sim=(simulate --model reduced --controller lqr --x0 pitch=0.1 --duration 0.5 --quiet)
"$work/venv/bin/twip" "${sim[@]}" -o venv.csv || fail "venv twip simulate"
"$build/twip" "${sim[@]}" -o tree.csv || fail "build tree twip simulate"
cmp venv.csv tree.csv || fail "venv twip simulate differs from the build tree's"
"$work/venv/bin/python3" - <<'PY' || fail "twip.simulate in the venv"
import twip
r = twip.simulate("reduced", None, twip.LQR(), x0={"pitch": 0.1}, duration=0.5)
assert r.status == "ok", r.status
PY
# The venv's twip draws its report with the package's own helper scripts (a marker line in
# the installed copy only; plot_results.py OUT_DIR).
scripts=$("$work/venv/bin/python3" -c "import os, twip; print(os.path.join(os.path.dirname(twip.__file__), 'share/twip/scripts'))")
sed -i "1a import os as _o, sys as _s; open(_o.path.join(_s.argv[1], 'packaged_scripts_used'), 'w').close()" \
  "$scripts/plot_results.py" || fail "no plot_results.py in $scripts"
write_tiny_study tiny.yaml "$src"
"$work/venv/bin/twip" run tiny.yaml -o study --quiet || fail "venv twip run"
[ -e study/packaged_scripts_used ] || fail "the venv's twip ran another plot script than its package's"
log "venv: import twip ($version), twip console script, same simulate bytes, packaged scripts"

python3_build() { (cd "$src" && /usr/bin/python3 -m build --no-isolation --wheel --outdir "$work/dist" .); }
python3_build >"$work/build.log" 2>&1 || { tail -n 40 "$work/build.log"; fail "python3 -m build --no-isolation --wheel"; }
wheel=$(ls "$work"/dist/twip-*.whl) || fail "no wheel"
log "wheel: $(basename "$wheel")"
case $(basename "$wheel") in *-cp3*-cp3*-linux_*.whl) ;; *) fail "not a CPython linux wheel: $wheel";; esac
/usr/bin/python3 - "$wheel" <<'PY' || fail "wheel contents"
import re, sys, zipfile
names = zipfile.ZipFile(sys.argv[1]).namelist()
need = ["twip/__init__.py", "twip/bin/twip", "twip/share/twip/scripts/plot_results.py", "twip/LICENSE"]
for n in need:
    assert n in names, n
assert any(n.startswith("twip/_twip") and n.endswith(".so") for n in names), names
meta = zipfile.ZipFile(sys.argv[1]).read([n for n in names if n.endswith("/METADATA")][0]).decode()
lines = meta.splitlines()
assert any(re.fullmatch(r"Requires-Dist: numpy ?\(?>=1\.21\)?", l) for l in lines), lines
assert "License: BSD-3-Clause" in lines and "Classifier: License :: OSI Approved :: BSD License" in lines, lines
assert any(n.endswith(".dist-info/LICENSE") for n in names), names
entry = zipfile.ZipFile(sys.argv[1]).read([n for n in names if n.endswith("/entry_points.txt")][0]).decode()
assert "twip = twip._cli:main" in entry, entry
PY
/usr/bin/python3 -m venv --system-site-packages "$work/venv2" || fail "second venv"
"$work/venv2/bin/pip" install "$wheel" >"$work/pip2.log" 2>&1 || { cat "$work/pip2.log"; fail "pip install the wheel"; }
[ "$("$work/venv2/bin/twip" --version)" = "$want" ] || fail "wheel's twip --version"
"$work/venv2/bin/python3" -c "import twip; assert 'twip ' + twip.__version__ == '$want'" || fail "wheel's import twip"
log "wheel installs into a fresh venv: twip --version and import twip agree"
