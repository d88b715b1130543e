"""twip.identify: the same library call as `twip identify`, the same numbers."""
import json

import numpy as np
import pytest

import twip
from conftest import run_cli

KEYS = ["chassis_mass", "motor_torque_constant"]


@pytest.fixture
def log(tmp_path):
    """A 1 s closed-loop log of a heavier robot with a stronger motor, written by twip simulate."""
    path = str(tmp_path / "log.csv")
    run_cli("simulate", "--model", "exact", "--set", "chassis_mass=1.3",
            "--set", "motor_torque_constant=0.0068", "--controller", "lqr", "--control-dt", "0.005",
            "--sample-dt", "0.005", "--x0", "pitch=0.1,v=0.3,heading_rate=0.5",
            "--voltage-offset", "R=0.8,L=-0.4,from=0.3", "--duration", "1", "-o", path)
    return path


def test_identify_equals_the_cli(log):
    result = twip.identify("exact", logs=[log], fit=KEYS)
    cli = json.loads(run_cli("identify", "--model", "exact", "--log", log, "--fit", ",".join(KEYS),
                             "--json").stdout)
    assert result["keys"] == KEYS
    assert isinstance(result["estimate"], np.ndarray)
    # One library function, the same log and the same thread-independent residuals: the same
    # doubles (JSON prints the shortest round-trip form).
    assert list(result["estimate"]) == [k["estimate"] for k in cli["keys"]]
    assert list(result["standard_error"]) == [k["standard_error"] for k in cli["keys"]]
    # Noise-free: the truth to 1e-4 (the C++ tests state the numerical reason).
    assert result["estimate"] == pytest.approx([1.3, 0.0068], rel=1e-4)
    assert result["identifiable"]
    assert isinstance(result["fitted"], twip.RobotParams)
    assert result["fitted"].chassis_mass == result["estimate"][0]


def test_identify_refuses_bad_input(log, tmp_path):
    with pytest.raises(ValueError, match="did you mean chassis_mass"):
        twip.identify("exact", logs=[log], fit=["chassis_mas"])
    bad = tmp_path / "bad.csv"
    bad.write_text("t,V_R,V_L,v,pitch [deg],pitch_rate,heading_rate\n0,0,0,0,0,0,0\n")
    with pytest.raises(ValueError, match="bad.csv: line 1: pitch: deg: wrong unit"):
        twip.identify("exact", logs=[str(bad)], fit=KEYS)


def sensor_log(log, tmp_path):
    """The fixture's run read through ideal gyros and encoders (the sensor model's formulas,
    docs/estimation.md): no state column, so identification runs the Kalman predictor."""
    data = np.genfromtxt(log, delimiter=",", names=True)
    path = tmp_path / "sensors.csv"
    columns = {"t": data["t"], "V_R": data["V_R"], "V_L": data["V_L"],
               "gyro_pitch": data["pitch_rate"],
               "gyro_yaw": data["heading_rate"] * np.cos(data["pitch"]),
               "encoder_R": data["wheel_angle_R"] - data["pitch"],
               "encoder_L": data["wheel_angle_L"] - data["pitch"]}
    rows = np.column_stack(list(columns.values()))
    np.savetxt(path, rows, delimiter=",", header=",".join(columns), comments="", fmt="%.17g")
    return str(path)


def test_kalman_predictor_equals_the_cli(log, tmp_path):
    sensors = sensor_log(log, tmp_path)
    result = twip.identify("exact", logs=[sensors], fit=KEYS, predictor="kalman")
    cli = json.loads(run_cli("identify", "--model", "exact", "--log", sensors, "--fit", ",".join(KEYS),
                             "--predictor", "kalman", "--json").stdout)
    assert result["method"] == "kalman"
    assert cli["method"].startswith("kalman")
    assert list(result["estimate"]) == [k["estimate"] for k in cli["keys"]]
    # Noise-free gyro and encoders: the truth to 1e-4 (tests/test_identification_kalman.cpp).
    assert result["estimate"] == pytest.approx([1.3, 0.0068], rel=1e-4)
    assert sorted(result["channel_weights"]) == ["encoder_L", "encoder_R", "gyro_pitch", "gyro_yaw"]
    with pytest.raises(ValueError, match="log_imu_height: -1: must be > 0"):
        twip.identify("exact", logs=[sensors], fit=KEYS, log_imu_height=-1)
    with pytest.raises(ValueError, match="predictor: ekf: expected auto, one-step or kalman"):
        twip.identify("exact", logs=[sensors], fit=KEYS, predictor="ekf")
    # compare on the sensor log: its channels, from the estimated first state, as the CLI's.
    compared = twip.compare(sensors, "exact", controller=twip.Controller("lqr", control_dt=0.005))
    cli = json.loads(run_cli("compare", sensors, "--model", "exact", "--controller", "lqr",
                             "--control-dt", "0.005", "--json").stdout)
    assert compared["channels"] == ["gyro_pitch", "gyro_yaw", "encoder_R", "encoder_L"]
    assert compared["nrmse"] == cli["nrmse"]


def test_compare_equals_the_cli(log):
    result = twip.compare(log, "exact", controller=twip.Controller("lqr", control_dt=0.005))
    cli = json.loads(run_cli("compare", log, "--model", "exact", "--controller", "lqr",
                             "--control-dt", "0.005", "--json").stdout)
    assert result["channels"] == list(twip.state_names())
    assert result["measured"].shape == result["simulated"].shape == (len(result["t"]), 6)
    # The same run pipeline on the same log: the same doubles.
    assert result["nrmse"] == cli["nrmse"]
    # The log's robot is heavier than the paper's: the paper robot's run differs visibly.
    assert result["nrmse"]["pitch"] > 1e-2


def test_compare_replays_an_excitation_as_the_cli_does(tmp_path):
    log = str(tmp_path / "excited.csv")
    run_cli("simulate", "--model", "exact", "--controller", "lqr", "--control-dt", "0.005",
            "--sample-dt", "0.005", "--duration", "2", "--x0", "pitch=0.05",
            "--excitation", "prbs:amplitude=1.5,bit_period=0.02,seed=7", "-o", log)
    result = twip.compare(log, "exact", controller=twip.Controller("lqr", control_dt=0.005),
                          excitation={"type": "prbs", "amplitude": 1.5, "bit_period": 0.02, "seed": 7})
    cli = json.loads(run_cli("compare", log, "--model", "exact", "--controller", "lqr",
                             "--control-dt", "0.005", "--excitation",
                             "prbs:amplitude=1.5,bit_period=0.02,seed=7", "--json").stdout)
    assert result["nrmse"] == cli["nrmse"]
    assert result["nrmse"]["pitch"] < 1e-5  # the log reproduced (tests/test_identification_cli.cpp)
    with pytest.raises(ValueError, match="excitation"):
        twip.compare(log, "exact", controller=twip.Controller("lqr", control_dt=0.005),
                     excitation={"type": "prbs", "amplitude": -1})


def test_compare_follows_a_logged_reference_as_the_cli_does(log, tmp_path):
    """A v_ref column: both front ends replay it through the one library function."""
    lines = open(log).read().splitlines()
    rows = [lines[0] + ",v_ref"] + [line + (",0.2" if float(line.split(",")[0]) >= 0.5 else ",0")
                                    for line in lines[1:]]
    driven = tmp_path / "driven.csv"
    driven.write_text("\n".join(rows) + "\n")
    result = twip.compare(str(driven), "exact", controller=twip.Controller("lqr", control_dt=0.005))
    cli = json.loads(run_cli("compare", str(driven), "--model", "exact", "--controller", "lqr",
                             "--control-dt", "0.005", "--json").stdout)
    assert result["reference"] == cli["reference"] == ["v_ref"]
    assert result["nrmse"] == cli["nrmse"]
    plain = twip.compare(log, "exact", controller=twip.Controller("lqr", control_dt=0.005))
    assert plain["reference"] == []
    assert result["nrmse"]["v"] != plain["nrmse"]["v"]  # the 0.2 m/s reference was followed


def test_excitation_keyword_equals_the_cli_flag(tmp_path):
    path = str(tmp_path / "cli.csv")
    run_cli("simulate", "--model", "reduced", "--controller", "lqr", "--control-dt", "0.005",
            "--duration", "0.5", "--excitation", "multisine:amplitude=2,f_min=0.5,f_max=8,tones=5,seed=3",
            "-o", path)
    result = twip.simulate("reduced", controller=twip.Controller("lqr", control_dt=0.005), duration=0.5,
                           excitation={"type": "multisine", "amplitude": 2, "f_min": 0.5, "f_max": 8,
                                       "tones": 5, "seed": 3})
    result.to_csv(str(tmp_path / "py.csv"))
    assert open(path).read() == open(tmp_path / "py.csv").read()
    with pytest.raises(ValueError, match="excitation.type"):
        twip.simulate("reduced", controller=twip.Controller("lqr", control_dt=0.005), duration=0.1,
                      excitation={"type": "chirp", "amplitude": 1})
