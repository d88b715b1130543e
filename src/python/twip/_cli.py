"""The `twip` console entry point of a pip-installed twip: runs the twip executable shipped in
the package (twip/bin/twip), with the same arguments, exit status and signals."""
import os
import shutil
import sys


def main():
    exe = os.path.join(os.path.dirname(os.path.abspath(__file__)), "bin", "twip")
    if not os.access(exe, os.X_OK):  # the module installed by CMake: the command is on PATH
        exe = shutil.which("twip") or ""
        if not exe or os.path.realpath(exe) == os.path.realpath(sys.argv[0]):
            print("twip: the twip executable is not installed beside the Python module",
                  file=sys.stderr)
            return 1
    os.execv(exe, [exe] + sys.argv[1:])
    return 1  # not reached


if __name__ == "__main__":
    sys.exit(main())
