"""twip.RobotParams: robot files, attributes and replace() with the robot files' checks."""
import re

import pytest

import twip
from conftest import run_cli, source_path


def robot_file_error(tmp_path, key, value):
    """The message of loading models/paper.yaml with `key: value` changed."""
    text = open(source_path("models", "paper.yaml")).read()
    text, n = re.subn(rf"^{key}:.*$", f"{key}: {value}", text, flags=re.M)
    assert n == 1
    path = tmp_path / "robot.yaml"
    path.write_text(text)
    with pytest.raises(ValueError) as error:
        twip.RobotParams.load(str(path))
    return str(error.value)


def test_load_paper_file_is_the_paper_robot(paper_file):
    params = twip.RobotParams.load(paper_file)
    assert params == twip.RobotParams.paper() == twip.RobotParams()
    # The paper's values (Nawawi et al. Sec. III), as docs/conventions.md lists them.
    assert params.chassis_mass == 1.13
    assert params.wheel_radius == 0.051
    assert params.motor_resistance == 3.0
    assert list(params.to_dict()) == list(twip.RobotParams.units())
    assert twip.RobotParams.units()["chassis_mass"] == "kg"


def test_replace_changes_only_the_given_keys():
    params = twip.RobotParams()
    heavier = params.replace(chassis_mass=1.5, wheel_radius=0.06)
    assert (heavier.chassis_mass, heavier.wheel_radius) == (1.5, 0.06)
    assert params.chassis_mass == 1.13  # immutable: a copy
    changed = {k for k, v in heavier.to_dict().items() if v != params.to_dict()[k]}
    assert changed == {"chassis_mass", "wheel_radius"}


@pytest.mark.parametrize("key,value", [("chassis_mass", -1), ("wheel_inertia", -0.5),
                                       ("motor_resistance", 0)])
def test_replace_refuses_what_a_robot_file_refuses_with_its_problem(tmp_path, key, value):
    with pytest.raises(ValueError) as error:
        twip.RobotParams().replace(**{key: value})
    message = str(error.value)
    assert message.startswith(f"RobotParams.replace: {key}: {value}: ")
    # Same problem text as the robot file's message (only the source differs).
    assert message.split(": ", 3)[3] == robot_file_error(tmp_path, key, value).split(": ", 3)[3]
    assert isinstance(error.value, twip.InputError)


def test_replace_refuses_unknown_keys_non_numbers_and_impossible_inertias():
    with pytest.raises(ValueError, match=r"chassis_mas: 2: unknown key; did you mean chassis_mass"):
        twip.RobotParams().replace(chassis_mas=2)
    with pytest.raises(ValueError, match=r"chassis_mass: 'heavy': not a number"):
        twip.RobotParams().replace(chassis_mass="heavy")
    with pytest.raises(ValueError, match=r"chassis_mass: True: not a number"):
        twip.RobotParams().replace(chassis_mass=True)
    with pytest.raises(ValueError, match=r"chassis_mass: nan: must be finite"):
        twip.RobotParams().replace(chassis_mass=float("nan"))
    # Principal inertias obey the triangle inequality: roll + yaw >= pitch.
    with pytest.raises(ValueError, match=r"RobotParams.replace: .*triangle"):
        twip.RobotParams().replace(chassis_pitch_inertia=0.1)


def test_load_names_the_missing_file(tmp_path):
    with pytest.raises(ValueError, match="nope.yaml"):
        twip.RobotParams.load(str(tmp_path / "nope.yaml"))


# The actuator's keys (docs/actuator.md): a geared robot with friction, a current limit and a
# dead band.
ACTUATOR = {"gear_ratio": 10.0, "gear_efficiency": 0.8, "motor_current_limit": 1.5,
            "motor_voltage_dead_band": 0.05, "motor_coulomb_friction": 5e-5,
            "motor_viscous_friction": 1e-6, "bearing_coulomb_friction": 2e-4,
            "bearing_viscous_friction": 1e-4, "friction_smoothing_speed": 0.01}
# Gear backlash excludes motor Coulomb friction (docs/actuator.md, "Backlash").
BACKLASH = {"gear_ratio": 10.0, "motor_viscous_friction": 1e-6, "bearing_coulomb_friction": 2e-4,
            "gear_backlash": 0.05}


@pytest.mark.parametrize("ACTUATOR", [ACTUATOR, BACKLASH], ids=["friction", "backlash"])
def test_actuator_keys_give_the_same_run_from_a_file_set_and_python(tmp_path, paper_file, ACTUATOR):
    """One declaration (robot_param_fields): robot file, --set and RobotParams.replace agree
    byte for byte on an lqr run of the geared robot on full's law."""
    robot = tmp_path / "geared.yaml"
    robot.write_text(open(paper_file).read() + "".join(f"{k}: {v!r}\n" for k, v in ACTUATOR.items()))
    params = twip.RobotParams().replace(**ACTUATOR)
    assert twip.RobotParams.load(str(robot)) == params
    assert all(twip.RobotParams.units()[k] is not None for k in ACTUATOR)
    common = ["--model", "exact", "--controller", "lqr", "--x0", "pitch=0.05", "--duration", "0.5"]
    run_cli("simulate", *common, "--params", str(robot), "-o", str(tmp_path / "file.csv"))
    sets = [a for k, v in ACTUATOR.items() for a in ("--set", f"{k}={v!r}")]
    run_cli("simulate", *common, *sets, "-o", str(tmp_path / "set.csv"))
    twip.simulate("exact", params=params, controller=twip.LQR(), x0={"pitch": 0.05},
                  duration=0.5).to_csv(str(tmp_path / "py.csv"))
    file_bytes = (tmp_path / "file.csv").read_bytes()
    assert (tmp_path / "set.csv").read_bytes() == file_bytes
    assert (tmp_path / "py.csv").read_bytes() == file_bytes
    # The keys act: the plain robot's run differs.
    run_cli("simulate", *common, "-o", str(tmp_path / "plain.csv"))
    assert (tmp_path / "plain.csv").read_bytes() != file_bytes
