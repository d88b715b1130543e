"""The Python front end's own forms: matrices as weights, callables as controllers, design
points, mujoco options, the columns' one declaration, reprs and the namespace."""
import types

import numpy as np
import pytest

import twip
from conftest import run_cli


def test_lqr_takes_a_diagonal_matrix_and_refuses_a_full_one():
    q = [400, 4, 100, 1, 100, 1.0]
    assert np.array_equal(twip.LQR(Q=np.diag(q)).gain("reduced"), twip.LQR(Q=q).gain("reduced"))
    assert np.array_equal(twip.LQR(Q=np.eye(6)).gain("reduced"), twip.LQR(Q=[1] * 6).gain("reduced"))
    full = np.eye(6)
    full[0, 2] = 0.5
    with pytest.raises(twip.InputError, match=r"twip.LQR: Q\[0\]\[2\]: 0.5: the weights are diagonal"):
        twip.LQR(Q=full)


def test_a_plain_callable_is_a_python_controller_and_other_objects_are_named():
    K = twip.LQR().gain("reduced")
    plain = twip.simulate("reduced", controller=lambda t, e, z: -K @ e, x0={"pitch": 0.1}, duration=1.0)
    wrapped = twip.simulate("reduced", controller=twip.PythonController(lambda t, e, z: -K @ e),
                            x0={"pitch": 0.1}, duration=1.0)
    assert plain.status == "ok" and np.array_equal(plain.V_R, wrapped.V_R)
    with pytest.raises(twip.InputError, match="twip.simulate: controller: 'lqr': expected None, a twip.Controller"):
        twip.simulate("reduced", controller="lqr")


def test_a_design_point_runs_as_the_clis_about(tmp_path):
    """Python's design_point and the CLI's --about: the same trim, gain and bytes."""
    cli_csv = tmp_path / "cli.csv"
    run_cli("simulate", "--model", "exact", "--controller", "lqr", "--about", "v=0.3,heading_rate=0.5",
            "--x0", "pitch=0.05", "--duration", "0.5", "-o", str(cli_csv))
    res = twip.simulate("exact", controller=twip.LQR(design_point={"v": 0.3, "heading_rate": 0.5}),
                        x0={"pitch": 0.05}, duration=0.5)
    res.to_csv(str(tmp_path / "py.csv"))
    assert (tmp_path / "py.csv").read_bytes() == cli_csv.read_bytes()
    # The robot settles onto the steady motion it is designed for (measured: v 0.3016 m/s,
    # heading rate 0.49998 rad/s at 2 s; the speed loop's slowest pole is ~1/s, hence 2 s and
    # 0.01 m/s, 1e-3 rad/s).
    long = twip.simulate("exact", controller=twip.LQR(design_point={"v": 0.3, "heading_rate": 0.5}),
                         x0={"pitch": 0.05}, duration=2.0)
    assert long.v[-1] == pytest.approx(0.3, abs=0.01)
    assert long.heading_rate[-1] == pytest.approx(0.5, abs=1e-3)


def test_mujoco_options_are_the_experiment_files_keys():
    fine = twip.ModelOptions(mujoco_timestep=0.0005, mujoco_contact="cylinder")
    assert fine.to_dict()["mujoco_timestep"] == 0.0005 and fine.to_dict()["mujoco_contact"] == "cylinder"
    with pytest.raises(twip.InputError, match=r"twip.ModelOptions: mujoco_timestep: 0.5: must be in \(0, 0.01\] s"):
        twip.ModelOptions(mujoco_timestep=0.5)
    with pytest.raises(twip.InputError, match="twip.ModelOptions: mujoco_timstep"):
        twip.ModelOptions(mujoco_timstep=0.001)
    # A coarser MuJoCo step changes the soft-contact run: the option reaches the plant.
    runs = [twip.simulate("mujoco", controller=twip.LQR(control_dt=0.005), x0={"pitch": 0.05},
                          duration=0.3, options=twip.ModelOptions(mujoco_timestep=dt)) for dt in (0.001, 0.002)]
    assert all(r.status == "ok" for r in runs) and not np.array_equal(runs[0].pitch, runs[1].pitch)


def test_columns_are_the_csvs_with_the_contact_columns(tmp_path):
    res = twip.simulate("exact", controller=twip.LQR(), x0={"pitch": 0.05}, duration=0.2)
    res.to_csv(str(tmp_path / "run.csv"))
    table = twip.read_csv(str(tmp_path / "run.csv"))
    assert res.columns == table.columns + ["penetration"]
    for name in table.columns:  # the CSV's cells are the arrays at 6 to 12 significant digits
        assert np.allclose(getattr(res, name), table[name], rtol=1e-5, atol=1e-12), name
    # The wheels carry the robot's weight: (1.13 + 2 * 0.03) kg * 9.81 m/s^2 at rest (the
    # start is not rest, so within the tilt's dynamic share).
    weight = (1.13 + 2 * 0.03) * 9.81
    assert res.normal_force_R_N[0] + res.normal_force_L_N[0] == pytest.approx(weight, rel=0.05)
    reduced = twip.simulate("reduced", controller=twip.LQR(), duration=0.1)
    assert "normal_force_R_N" not in reduced.columns
    with pytest.raises(AttributeError, match="normal_force_R_N: the reduced model computes no contact forces"):
        reduced.normal_force_R_N


def test_reprs_say_what_they_hold():
    lin = twip.linearize("exact", about={"v": 0.3})
    assert repr(lin).startswith("Linearization(exact about the trim v=0.3 m/s") and "V_R" in repr(lin)
    assert repr(twip.linearize("reduced")).startswith("Linearization(reduced at upright rest")
    res = twip.simulate("reduced", controller=twip.LQR(), duration=0.1)
    assert repr(res).startswith("SimulationResult(model=reduced, controller=lqr, status=ok, 11 samples")


def test_the_namespace_holds_twips_names_only():
    public = [name for name in dir(twip) if not name.startswith("_")]
    assert sorted(public) == sorted(twip.__all__)
    assert not any(isinstance(getattr(twip, name), types.ModuleType) for name in public)
    assert "np" not in dir(twip) and "os" not in dir(twip)
