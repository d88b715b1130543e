"""Shared fixtures of the Python API tests: the CLI and source tree ctest passes in."""
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("TWIP_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(__file__))))
CLI = os.environ.get("TWIP_CLI", os.path.join(SOURCE_DIR, "build", "twip"))


def source_path(*parts):
    return os.path.join(SOURCE_DIR, *parts)


def run_cli(*args, check=True):
    """Runs `twip ARGS`; its stdout (text). A non-zero exit fails the test when `check`."""
    done = subprocess.run([CLI, *args], capture_output=True, text=True, timeout=120)
    if check and done.returncode != 0:
        pytest.fail(f"twip {' '.join(args)} exited {done.returncode}: {done.stderr}")
    return done


@pytest.fixture
def paper_file():
    return source_path("models", "paper.yaml")
