"""examples/python/quickstart.py runs as a user runs it and shows the physics it claims."""
import os
import subprocess
import sys

from conftest import source_path


def test_quickstart_runs_and_plots(tmp_path):
    out = tmp_path / "quickstart.png"
    done = subprocess.run([sys.executable, source_path("examples", "python", "quickstart.py"),
                           str(out)], capture_output=True, text=True, timeout=120,
                          env=dict(os.environ, MPLBACKEND="Agg"))
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    # Upright rest is unstable (one positive real pole), the pair is controllable, and both
    # closed loops recover from 10 degrees.
    assert "controllable: True" in lines
    assert any(line.startswith("continuous: ok") for line in lines), done.stdout
    assert any(line.startswith("python 1 kHz: ok") for line in lines), done.stdout
    # It shows the voltage it needs: more than the 12 V supply from 10 degrees (51 V on exact),
    # and the same gain limited to 12 V does not recover.
    continuous = next(line for line in lines if line.startswith("continuous:"))
    assert float(continuous.split("peak |V| ")[1].split(" V")[0]) > 12
    assert any(line.startswith("12 V limit: fell, peak |V| 12.00 V") for line in lines), done.stdout
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10_000
