"""twip.view (docs/viewer.md): the bytes of `twip view` for the same trajectories; bad input is
an InputError (a ValueError) naming the file and field, and nothing is written."""
import json
import pathlib

import pytest

import twip
from conftest import run_cli


@pytest.fixture
def trajectories(tmp_path):
    paths = []
    for model in ("reduced", "full"):
        out = tmp_path / f"{model}.csv"
        run_cli("simulate", "--quiet", "--model", model, "--controller", "lqr",
                "--x0", "pitch=0.2,heading_rate=2", "--duration", "1", "-o", str(out))
        paths.append(out)
    return paths


def test_view_writes_the_bytes_of_the_cli(trajectories, tmp_path):
    run_cli("view", *map(str, trajectories), "-o", str(tmp_path / "cli.html"))
    # pathlib paths and str: os.fspath of each
    assert twip.view(trajectories, tmp_path / "py.html") == str(tmp_path / "py.html")
    assert (tmp_path / "py.html").read_bytes() == (tmp_path / "cli.html").read_bytes()
    twip.view(str(trajectories[0]), str(tmp_path / "one.html"))
    run_cli("view", str(trajectories[0]), "-o", str(tmp_path / "one_cli.html"))
    assert (tmp_path / "one.html").read_bytes() == (tmp_path / "one_cli.html").read_bytes()


def test_bad_input_raises_naming_the_file_and_field(trajectories, tmp_path):
    sidecar = json.loads(pathlib.Path(str(trajectories[0]) + ".json").read_text())
    sidecar["columns"][2]["name"] = "speed"
    bad = tmp_path / "bad.csv"
    bad.write_bytes(trajectories[0].read_bytes())
    pathlib.Path(str(bad) + ".json").write_text(json.dumps(sidecar))
    with pytest.raises(twip.InputError, match=r"bad\.csv\.json: columns\[2\]\.name: speed: not a trajectory column"):
        twip.view([bad], tmp_path / "v.html")
    with pytest.raises(ValueError, match=r"missing\.csv"):
        twip.view([tmp_path / "missing.csv"], tmp_path / "v.html")
    with pytest.raises(twip.InputError, match=r"twip.view: out: .*v\.txt: the output must end in \.html"):
        twip.view(trajectories, tmp_path / "v.txt")
    with pytest.raises(twip.InputError, match=r"twip.view: trajectories\[0\]: 3: expected a path"):
        twip.view([3], tmp_path / "v.html")
    assert not (tmp_path / "v.html").exists()
