"""run_experiment and load_results: the study runner's folder, read back as arrays."""
import numpy as np
import pytest

import twip
from conftest import source_path

DISTURBANCE = {"type": "force_pulse", "t": 0.5, "duration": 0.1, "force": 2.0, "height": 0.07}

EXPERIMENT = f"""
name: api
robot: {source_path("models", "paper.yaml")}
models: [paper, reduced]
scenario:
  x0: {{pitch: 0.3}}
  duration: 1.5
  disturbances: [{{type: force_pulse, t: 0.5, duration: 0.1, force: 2, height: 0.07}}]
controllers:
  - {{name: lqr, type: lqr}}
  - {{name: pp, type: pp, control_dt: 0.01}}
"""


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    folder = tmp_path_factory.mktemp("study")
    path = folder / "api.yaml"
    path.write_text(EXPERIMENT)
    failed = twip.run_experiment(str(path), str(folder / "out"), jobs=1, report=False)
    assert failed == 0
    return twip.load_results(str(folder / "out"))


def test_runs_table_and_trajectories_equal_simulate_byte_for_byte(results, tmp_path):
    runs = results.runs
    assert len(runs) == 4 and set(runs["status"]) == {"ok"}
    controllers = {"lqr": twip.LQR(), "pp": twip.PolePlacement(control_dt=0.01)}
    for row in runs.records:
        res = twip.simulate(row["model"], twip.RobotParams(), controllers[row["controller"]],
                            x0={"pitch": 0.3}, duration=1.5, disturbances=[DISTURBANCE])
        res.to_csv(str(tmp_path / "module.csv"))
        stored = results.folder + "/" + row["trajectory"]
        assert (tmp_path / "module.csv").read_bytes() == open(stored, "rb").read(), row["trajectory"]
        table = results.trajectory(row["trajectory"])
        # The CSV holds 12 significant digits of each value.
        np.testing.assert_allclose(table["pitch"], res.pitch, rtol=1e-11, atol=1e-14)
        assert row["max_abs_pitch_rad"] == pytest.approx(res.metrics["max_abs_pitch_rad"], rel=1e-9)


def test_linearizations_and_experiment_json_are_read_as_arrays(results):
    models = results.linearizations["models"]
    for model in ("paper", "reduced"):
        assert np.array_equal(models[model]["A"], twip.linearize(model).A)
    design = [d for d in results.linearizations["designs"] if d["controller"] == "lqr"][0]
    assert np.array_equal(np.array(design["K"]), twip.LQR().gain(design["model"]))
    assert results.experiment["name"] == "api"
    assert results.bisection is None or len(results.bisection) == 0


def test_bad_experiment_and_folders_raise(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(EXPERIMENT.replace("duration: 1.5", "duration: -1"))
    with pytest.raises(ValueError, match=r"bad.yaml: .*duration: -1"):
        twip.run_experiment(str(bad), str(tmp_path / "out"))
    assert not (tmp_path / "out").exists()  # refused before anything is written
    with pytest.raises(ValueError, match="runs.csv: missing"):
        twip.load_results(str(tmp_path))
    with pytest.raises(ValueError, match=r"shard: 3/2: expected"):
        twip.run_experiment(str(bad), str(tmp_path / "o"), shard=(3, 2))
