"""twip.simulate: the CLI's trajectories, Python controllers, scenarios and bad input."""
import numpy as np
import pytest

import twip
from conftest import run_cli


# The paper's pp from 0.3 rad on full asks ~1100 V and its normal force on the left wheel turns
# negative after 13 ms: the run ends "lifted" (exit 3 from the CLI, data still written), with
# the contact-force columns in both CSVs.
@pytest.mark.parametrize("model,controller,flags,python_controller,status", [
    ("paper", "lqr", [], twip.LQR(), "ok"),
    ("reduced", "pismc", [], twip.PISMC(), "ok"),  # 1 kHz zero-order hold, sgn switching
    ("full", "pp", ["--control-dt", "0.001"], twip.PolePlacement(control_dt=0.001), "lifted"),
])
def test_trajectory_csv_is_the_clis_byte_for_byte(tmp_path, model, controller, flags,
                                                  python_controller, status):
    cli_csv = tmp_path / "cli.csv"
    done = run_cli("simulate", "--model", model, "--controller", controller, *flags,
                   "--x0", "pitch=0.3,heading=0.1", "--duration", "1.5", "-o", str(cli_csv),
                   check=False)
    assert done.returncode == (0 if status == "ok" else 3), done.stderr
    res = twip.simulate(model, twip.RobotParams(), python_controller,
                        x0={"pitch": 0.3, "heading": 0.1}, duration=1.5)
    res.to_csv(str(tmp_path / "module.csv"))
    assert (tmp_path / "module.csv").read_bytes() == cli_csv.read_bytes()
    assert res.status == status and (res.reason == "") == (status == "ok")
    assert res.t[0] == 0 and res.t[-1] == pytest.approx(1.5, abs=1e-12)
    assert res.pitch[0] == 0.3 and res.columns[:3] == ["t", "s", "v"]


@pytest.mark.parametrize("control_dt", [0.0, 0.001])
def test_python_lqr_callback_reproduces_the_built_in_lqr(control_dt):
    lqr = twip.LQR(control_dt=control_dt)
    K = lqr.gain("paper")
    built_in = twip.simulate("paper", controller=lqr, x0={"pitch": 0.4}, duration=3.0)
    callback = twip.PythonController(lambda t, e, z: -K @ e, control_dt=control_dt)
    python = twip.simulate("paper", controller=callback, x0={"pitch": 0.4}, duration=3.0)
    assert python.status == built_in.status == "ok"
    # Same law, same integrator: only the summation order of K e may differ (NumPy vs Eigen),
    # a few ulps (1e-16 relative) of u per call; the closed loop is stable, so these do not
    # grow, and the adaptive step sequence (1e-8 tolerance) stays the same unless a step sits
    # on its accept/reject edge. 1e-12 (1e4 ulps of the O(1) states) bounds that drift.
    # Measured: 0 (bit-identical runs), while K * (1 + 1e-9) moves the states by 8e-7.
    for column in ("s", "v", "pitch", "pitch_rate", "heading", "heading_rate", "V_R", "V_L"):
        np.testing.assert_allclose(getattr(python, column), getattr(built_in, column),
                                   rtol=0, atol=1e-12, err_msg=column)
    assert len(python) == len(built_in)


def test_controller_state_integrates_with_the_plant():
    K = twip.LQR().gain("paper")
    # z' = pitch: an integrator state carried by the plant's integrator (continuous control).
    integrator = twip.PythonController(lambda t, e, z: -K @ e, state_dim=1,
                                       state_rate=lambda t, e, z: [e[2]])
    res = twip.simulate("paper", controller=integrator, x0={"pitch": 0.3}, duration=2.0,
                        sample_dt=0.001)
    assert res.z.shape == (len(res), 1)
    # Trapezoid rule on the 1 ms samples: error <= T^2/12 max|pitch''| t ~ 1e-7 * 2 s * 400.
    trapezoid = np.concatenate([[0], np.cumsum(np.diff(res.t) * (res.pitch[1:] + res.pitch[:-1]) / 2)])
    np.testing.assert_allclose(res.z[:, 0], trapezoid, rtol=0, atol=1e-4)
    # A sampled discrete update z[k+1] = z + T e_pitch counts the control instants.
    counter = twip.PythonController(lambda t, e, z: -K @ e, state_dim=1, control_dt=0.001,
                                    update=lambda t, e, z, T: z + 1)
    assert twip.simulate("paper", controller=counter, x0={"pitch": 0.1}, duration=0.5).status == "ok"


def test_a_python_error_in_the_law_is_raised_by_simulate():
    def law(t, e, z):
        if t > 0.2:
            raise ZeroDivisionError("law failed at t > 0.2")
        return [0.0, 0.0]
    for model in ("paper", "full"):
        with pytest.raises(ZeroDivisionError, match="law failed"):
            twip.simulate(model, controller=twip.PythonController(law), duration=1.0)
    with pytest.raises(ValueError, match=r"law at t = 0 s returned \[1, 2, 3\]: expected 2 numbers"):
        twip.simulate("paper", controller=twip.PythonController(lambda t, e, z: [1, 2, 3]))
    with pytest.raises(ValueError, match="not finite"):
        twip.simulate("paper", controller=twip.PythonController(lambda t, e, z: [np.nan, 0]))


def test_scenario_metrics_and_status():
    # No controller: the robot falls from 0.3 rad; the run stops at stop_pitch.
    fell = twip.simulate("paper", x0=[0, 0, 0.3, 0, 0, 0], duration=5.0)
    assert fell.status == "fell" and "pitch" in fell.reason
    assert abs(fell.pitch[-1]) >= 1.2 and fell.t[-1] < 5.0
    res = twip.simulate("paper", controller=twip.LQR(), x0={"pitch": 0.2}, duration=3.0,
                        disturbances=[{"type": "impulse", "t": 1.0, "impulse": 0.5, "height": 0.07}])
    assert res.status == "ok"
    assert res.metrics["max_abs_pitch_rad"] == pytest.approx(np.abs(res.pitch).max(), rel=1e-12)
    assert res.stats["steps"] > 0


def test_bad_scenarios_raise_with_the_experiment_files_keys():
    cases = [
        (dict(duration=-1), r"twip.simulate: duration: -1: "),
        (dict(x0={"tilt": 0.1}), r"twip.simulate: x0.tilt: 0.1: unknown key"),
        (dict(x0=[0, 1]), r"x0: \[0, 1\]: expected 6 numbers"),
        (dict(disturbances=[{"type": "kick", "t": 1}]), r"disturbances\[0\].type: kick: unknown disturbance"),
        (dict(disturbances=[{"type": "impulse"}]), r"disturbances\[0\].t: <missing>: required number is missing"),
        (dict(measurement={"delay": 0.01}), r"measurement: .*need a sampled controller"),
        (dict(voltage_offset={"X": 1}), r"voltage_offset.X: 1: unknown key; did you mean L"),
        (dict(measurement={"seed": 1.5}), r"measurement.seed: 1.5: expected an integer >= 0"),
    ]
    for kwargs, message in cases:
        with pytest.raises(ValueError, match=message):
            twip.simulate("paper", controller=twip.LQR(), **kwargs)
    # A controller's reference list is read as a scenario's `reference` (the file's keys).
    with pytest.raises(ValueError, match=r"twip.LQR: reference\[0\].w: 1: unknown key"):
        twip.LQR(reference=[{"t": 0, "w": 1}])
    with pytest.raises(ValueError, match=r"twip.LQR: reference\[1\].t: 0.5: reference times must increase"):
        twip.LQR(reference=[{"t": 1, "v": 0.1}, {"t": 0.5, "v": 0.2}])
    with pytest.raises(ValueError, match=r"PythonController: state_rate: None: a controller state"):
        twip.PythonController(lambda t, e, z: [0, 0], state_dim=2)
    with pytest.raises(ValueError, match=r"twip.Gains: K\[V_R\]\[pitch\]: inf: must be finite"):
        twip.Gains(np.full((2, 6), [0, 0, np.inf, 0, 0, 0]))
    with pytest.raises(ValueError, match=r"twip.Gains: K: 6x2: expected 2 rows"):
        twip.Gains(np.zeros((6, 2)))
    with pytest.raises(ValueError, match=r"twip.PISMC: C: \[\[1, 1, 1, 1, 1, 1\]\]: expected 2 rows of 6 numbers"):
        twip.PISMC(C=np.ones((1, 6)))
