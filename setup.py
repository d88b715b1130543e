"""pip install . / python3 -m build --no-isolation: builds twip with the project's CMake.

setuptools (Debian bookworm's python3-setuptools; scikit-build-core is not packaged there)
calls CMake for the targets `twip` and `twip_python_module` in build-pip/ (kept between
builds; ccache is used when installed) with the interpreter pip runs, then lays out the package:

    twip/__init__.py, _controllers.py, _results.py, _cli.py   the pure Python part
    twip/_twip.cpython-*.so                                   the extension
    twip/bin/twip                                             the command (console script twip)
    twip/share/twip/scripts/                                  the report's helper scripts

Environment: TWIP_CMAKE_ARGS (extra configure arguments), TWIP_BUILD_JOBS (default: the CPUs
this process may use). docs/packaging.md.
"""
import glob
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

from setuptools import Distribution, setup
from setuptools.command.build_py import build_py

ROOT = os.path.dirname(os.path.abspath(__file__))
SCRIPTS = ["plot_results.py", "plot_margins.py", "plot_figure.py", "animate.py", "script_exit.py", "run_columns.json"]


def twip_version():
    """twip --version's string, from the same CMake script the build uses."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "version.cpp")
        subprocess.run(["cmake", "-DSOURCE_DIR=" + ROOT, "-DFALLBACK=" + project_version(),
                        "-DOUTPUT=" + out, "-P", os.path.join(ROOT, "cmake", "twip_version.cmake")],
                       check=True, stdout=subprocess.DEVNULL)
        with open(out) as f:
            return re.search(r'return "([^"]*)"', f.read()).group(1)


def project_version():
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        return re.search(r"project\(twip VERSION ([0-9.]+)", f.read()).group(1)


def build_jobs():
    if os.environ.get("TWIP_BUILD_JOBS"):
        return os.environ["TWIP_BUILD_JOBS"]
    return str(max(1, len(os.sched_getaffinity(0))))


class CMakeBuild(build_py):
    """build_py that builds the C++ parts with CMake (build-pip/, the same depth as build/, so
    ccache with CCACHE_BASEDIR reuses its objects) and copies the package into build_lib."""

    def run(self):
        build_dir = os.path.join(ROOT, "build-pip")
        configure = ["cmake", "-S", ROOT, "-B", build_dir, "-DCMAKE_BUILD_TYPE=Release",
                     "-DBUILD_TESTING=OFF", "-DTWIP_PYTHON=ON",
                     "-DPython_EXECUTABLE=" + sys.executable]
        if shutil.which("ccache"):
            configure += ["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache", "-DCMAKE_C_COMPILER_LAUNCHER=ccache"]
        configure += shlex.split(os.environ.get("TWIP_CMAKE_ARGS", ""))
        env = dict(os.environ)
        env.setdefault("CCACHE_BASEDIR", ROOT)  # objects shared with the project's build/
        subprocess.run(configure, check=True, env=env)
        subprocess.run(["cmake", "--build", build_dir, "-j", build_jobs(), "--target", "twip",
                        "twip_python_module"], check=True, env=env)
        package = os.path.join(self.build_lib, "twip")
        shutil.rmtree(package, ignore_errors=True)
        shutil.copytree(os.path.join(build_dir, "python", "twip"), package,
                        ignore=shutil.ignore_patterns("__pycache__"))
        os.makedirs(os.path.join(package, "bin"))
        shutil.copy2(os.path.join(build_dir, "twip"), os.path.join(package, "bin", "twip"))
        scripts = os.path.join(package, "share", "twip", "scripts")
        os.makedirs(scripts)
        for name in SCRIPTS:
            shutil.copy2(os.path.join(ROOT, "src", "io", name), scripts)
        shutil.copy2(os.path.join(ROOT, "LICENSE"), package)
        if not glob.glob(os.path.join(package, "_twip*.so")):
            raise RuntimeError("the CMake build made no twip._twip extension")


class BinaryDistribution(Distribution):
    """A platform wheel (cp3X-cp3X-linux_*): the package holds compiled code."""

    def has_ext_modules(self):
        return True


setup(version=twip_version(), packages=["twip"], package_dir={"twip": "src/python/twip"},
      cmdclass={"build_py": CMakeBuild}, distclass=BinaryDistribution, zip_safe=False)
