"""The equivalence matrix: every controller kind of the kind table on reduced, exact and full,
the same specification through YAML (`twip run` of a generated experiment file), the CLI
(`twip simulate`) and Python (`twip.simulate`). The three trajectories must be the same bytes:
the three front ends feed one run pipeline (src/experiment/runner/run_pipeline.cpp), so any
difference is a front end reading a key differently (a default, a unit, a dropped key), not
round-off: no tolerance is justified.

Short runs (0.3 s from a 0.05 rad tilt, control at 5 ms, which every kind takes: lqg and
complementary read sensors and need a sampled law) keep the 24 cells of the matrix to seconds.
The kinds' own keys are their defaults: the CLI cannot set every kind's keys yet (its flags
are being derived from the kind table), and defaults are what all three must agree on first.
"""
import json
import os

import numpy as np
import pytest

import twip
from conftest import run_cli, source_path

MODELS = ["reduced", "exact", "full"]
CONTROL_DT = 0.005
DURATION = 0.3
PITCH0 = 0.05
# The registries, enumerated: a new kind joins the matrix without an edit here.
KINDS = twip.controller_kinds()


@pytest.fixture(scope="module")
def gain_file(tmp_path_factory):
    """A gain file for kind gains: the paper robot's LQR gain on the reduced model."""
    path = tmp_path_factory.mktemp("gains") / "K.json"
    path.write_text(json.dumps({"K": twip.LQR().gain("reduced").tolist()}))
    return str(path)


def kind_keys(kind, gain_file):
    """The keys of the specification besides type: the gain file for gains."""
    return {"gains": gain_file} if kind == "gains" else {}


@pytest.fixture(scope="module")
def yaml_runs(tmp_path_factory, gain_file):
    """One generated experiment file with every kind and model, run by `twip run`."""
    folder = tmp_path_factory.mktemp("yaml")
    controllers = [dict(name=kind, type=kind, control_dt=CONTROL_DT, **kind_keys(kind, gain_file))
                   for kind in KINDS]
    experiment = {
        "name": "equivalence", "robot": source_path("models", "paper.yaml"), "models": MODELS, "controllers": controllers,
        "scenario": {"x0": {"pitch": PITCH0}, "duration": DURATION}, "trajectories": "all",
    }
    path = folder / "equivalence.yaml"
    path.write_text(json.dumps(experiment))  # JSON is YAML
    done = run_cli("run", str(path), "-o", str(folder / "out"), "--quiet", "--no-report",
                   check=False)
    assert done.returncode in (0, 3), done.stderr  # 3: some run did not end ok
    return folder / "out"


def test_the_matrix_covers_every_kind_and_the_models():
    assert len(KINDS) == 8 and set(MODELS) <= set(twip.model_names())
    assert {"none", "pp", "pismc", "lqr", "gains", "lqg", "lqi", "complementary"} == set(KINDS)


@pytest.mark.parametrize("model", MODELS)
@pytest.mark.parametrize("kind", KINDS)
def test_yaml_cli_and_python_give_the_same_trajectory(tmp_path, yaml_runs, gain_file, kind, model):
    yaml_csv = yaml_runs / "trajectories" / f"{model}_{kind}.csv"
    assert yaml_csv.is_file(), f"twip run wrote no trajectory for {kind} on {model}"

    cli_csv = tmp_path / "cli.csv"
    controller = f"gains:{gain_file}" if kind == "gains" else kind
    done = run_cli("simulate", "--model", model, "--controller", controller,
                   "--control-dt", str(CONTROL_DT), "--x0", f"pitch={PITCH0}",
                   "--duration", str(DURATION), "-o", str(cli_csv), check=False)
    assert done.returncode in (0, 3), done.stderr  # 3: the run did not end ok (data written)

    res = twip.simulate(model, controller=twip.Controller(kind, control_dt=CONTROL_DT,
                                                          **kind_keys(kind, gain_file)),
                        x0={"pitch": PITCH0}, duration=DURATION)
    py_csv = tmp_path / "python.csv"
    res.to_csv(str(py_csv))

    assert cli_csv.read_bytes() == yaml_csv.read_bytes(), f"CLI differs from YAML: {kind} on {model}"
    assert py_csv.read_bytes() == yaml_csv.read_bytes(), f"Python differs from YAML: {kind} on {model}"
    # Not a matrix of empty runs: the whole duration simulated, and the law acted.
    assert res.t[-1] == pytest.approx(DURATION, abs=1e-12) and len(res) == 31
    if kind != "none":
        assert np.max(np.abs(res.V_R)) > 0.01


@pytest.mark.parametrize("kind", KINDS)
def test_every_front_end_has_every_kind(kind, gain_file):
    """Each kind is reachable from each front end: Python's generic Controller (and its typed
    wrapper, through the same path), the CLI's --controller and an experiment file (the matrix
    above). A kind a front end cannot make fails here by name."""
    made = twip.Controller(kind, **kind_keys(kind, gain_file))
    assert made.type == kind and made.label == kind
    help_text = run_cli("simulate", "--help", check=False)
    form = "gains:FILE" if kind == "gains" else kind
    assert form in help_text.stdout + help_text.stderr, f"twip simulate --help lacks {form}"


def test_typed_wrappers_go_through_the_generic_controller(gain_file):
    K = twip.LQR().gain("reduced")
    pairs = [(twip.LQR(Q=[1, 2, 3, 4, 5, 6]), twip.Controller("lqr", Q=[1, 2, 3, 4, 5, 6])),
             (twip.PolePlacement(balance_poles=[-2, -9, -50, -80]),
              twip.Controller("pp", balance_poles=[-2, -9, -50, -80])),
             (twip.PISMC(eta=50), twip.Controller("pismc", eta=50, control_dt=0.001)),
             (twip.Gains(K), twip.Controller("gains", K=K))]
    for typed, generic in pairs:
        assert repr(typed) == repr(generic)
        assert np.array_equal(typed.gain("reduced"), generic.gain("reduced"))
    # The same messages as an experiment file (its reader reads the keys).
    with pytest.raises(twip.InputError, match=r"twip.LQR: R\[1\]: -1: LQR input weights must be > 0"):
        twip.LQR(R=[1, -1])
    with pytest.raises(twip.InputError, match=r"twip.Controller: R\[1\]: -1: LQR input weights"):
        twip.Controller("lqr", R=[1, -1])


@pytest.mark.parametrize("kind", KINDS)
def test_python_takes_every_key_of_every_kind(kind, gain_file):
    """Each key of the kind table's declaration (twip.controller_keys) is a keyword of
    twip.Controller: given its default, the controller is the default one (same gain on
    reduced, same run). A key Python could not pass, or read differently, fails here by name."""
    base = dict(control_dt=CONTROL_DT, **kind_keys(kind, gain_file))
    default = twip.Controller(kind, **base)
    reference = twip.simulate("reduced", controller=default, x0={"pitch": PITCH0}, duration=0.1)
    for key, value in twip.controller_keys(kind).items():
        if key in base:
            continue
        given = twip.Controller(kind, **base, **{key: value})
        assert np.array_equal(given.gain("reduced"), default.gain("reduced")), key
        run = twip.simulate("reduced", controller=given, x0={"pitch": PITCH0}, duration=0.1)
        assert np.array_equal(run.V_R, reference.V_R) and np.array_equal(run.V_L, reference.V_L), key
    assert kind == "none" or twip.controller_keys(kind), f"{kind} declares no keys"
