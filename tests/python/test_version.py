"""twip.__version__ is twip --version's string and the one experiment.json records."""
import json
import re

import twip
from conftest import run_cli, source_path


def test_version_is_the_cli_version():
    assert run_cli("--version").stdout == f"twip {twip.__version__}\n"
    assert re.fullmatch(r"\d+\.\d+\.\d+(\+[0-9a-z]+(\.[0-9a-z]+)*)?", twip.__version__)


def test_a_python_study_records_it_in_experiment_json(tmp_path):
    study = tmp_path / "tiny.yaml"
    study.write_text(f"""name: tiny
robot: {source_path("models", "paper.yaml")}
models: [reduced]
controllers: [{{name: lqr, type: lqr, control_dt: 0.002}}]
scenarios: [{{name: tilt, x0: {{pitch: 0.1}}, duration: 0.2, sample_dt: 0.01}}]
""")
    twip.run_experiment(str(study), str(tmp_path / "out"), report=False)
    written = json.loads((tmp_path / "out" / "experiment.json").read_text())
    assert written["twip_version"] == twip.__version__
