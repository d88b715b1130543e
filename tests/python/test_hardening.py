"""Issue 23 (round three) in Python: no call ends the interpreter, every bad argument is an
exception naming it, nothing is written where it was not asked. Each case runs in a fresh
/usr/bin/python3 subprocess, so a crash (signal) fails the case instead of the suite."""
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest

from conftest import source_path

PYTHON = "/usr/bin/python3"


def run_python(code, cwd, timeout=120):
    """Runs `code` (after `import twip, numpy as np`) in a subprocess: (returncode, stdout, stderr)."""
    script = "import twip, numpy as np\n" + textwrap.dedent(code)
    done = subprocess.run([PYTHON, "-c", script], cwd=cwd, capture_output=True, text=True,
                          timeout=timeout, env=dict(os.environ))
    return done.returncode, done.stdout, done.stderr


def expect_exception(code, cwd, exception, *fragments):
    """`code` raises `exception` (a name) whose message holds every fragment; no crash."""
    rc, out, err = run_python(f"""
        try:
{textwrap.indent(textwrap.dedent(code), ' ' * 12)}
        except {exception} as e:
            print("RAISED", repr(str(e)))
        else:
            print("NO EXCEPTION")
        """, cwd)
    assert rc == 0, f"exit {rc} (a negative one is a signal): {err[-2000:]}"
    assert "RAISED" in out, out + err
    for fragment in fragments:
        assert fragment in out, out


def small_study(tmp_path):
    (tmp_path / "small.yaml").write_text(
        f"name: small\nrobot: {source_path('models', 'paper.yaml')}\nmodels: [reduced]\n"
        "controllers: [{type: lqr}]\nscenarios:\n  - {name: tilt, x0: {pitch: 0.1}, duration: 0.2}\n")
    return "small.yaml"


# ------------------------------------------------------------------ 8: never a crash

def test_every_class_refuses_an_uninitialized_instance(tmp_path):
    # The mechanism: every class of twip._twip, made by __new__ without __init__, then every
    # attribute and method touched (called without arguments) and repr/len/iter: TypeError or
    # a normal exception, never a signal or garbage.
    rc, out, err = run_python("""
        import twip._twip as m
        touched = 0
        for name in dir(m):
            cls = getattr(m, name)
            if not isinstance(cls, type) or issubclass(cls, BaseException):
                continue
            try:
                obj = cls.__new__(cls)
            except TypeError:
                continue
            for attr in dir(cls):
                if attr.startswith("__") and attr not in ("__repr__", "__len__", "__iter__"):
                    continue
                try:
                    value = getattr(obj, attr)
                    if callable(value):
                        value()
                except Exception:
                    pass
                touched += 1
        print("TOUCHED", touched)
        """, tmp_path)
    assert rc == 0, f"exit {rc}: {err[-2000:]}"
    assert "TOUCHED" in out


@pytest.mark.parametrize("expression", [
    "twip.SimulationResult.__new__(twip.SimulationResult).controller",
    "twip.Controller.__new__(twip.Controller).gain('paper')",
    "twip.Controller.__new__(twip.Controller).control_dt",
    "repr(twip.ModelOptions.__new__(twip.ModelOptions))",
    "twip.RobotParams.__new__(twip.RobotParams).chassis_mass",
])
def test_uninitialized_object_is_a_type_error(tmp_path, expression):
    expect_exception(expression, tmp_path, "TypeError", "never initialized")


@pytest.mark.parametrize("expression", [
    "twip.lyap(np.zeros((0, 0)), np.zeros((0, 0)))",
    "twip.lqr(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((0, 0)), np.eye(1))",
    "twip.lqr(np.zeros((0, 0)), np.zeros((0, 0)), np.zeros((0, 0)), np.zeros((0, 0)))",
    "twip.place(np.zeros((0, 0)), np.zeros((0, 1)), [])",
    "twip.ctrb_rank(np.zeros((0, 0)), np.zeros((0, 1)))",
])
def test_empty_matrices_never_crash(tmp_path, expression):
    rc, out, err = run_python(f"""
        try:
            print("RESULT", {expression})
        except ValueError as e:
            print("RAISED", e)
        """, tmp_path)
    assert rc == 0, f"exit {rc}: {err[-2000:]}"
    assert "RESULT" in out or "RAISED" in out


@pytest.mark.parametrize("jobs", ["10**6", "-1", "2**70", "True", "1.5"])
def test_run_experiment_jobs_checked_as_the_cli_does(tmp_path, jobs):
    study = small_study(tmp_path)
    expect_exception(f"twip.run_experiment({study!r}, 'out', jobs={jobs})", tmp_path,
                     "ValueError", "jobs", "whole number from 0 to 1024")
    assert not (tmp_path / "out").exists()


def test_huge_max_steps_is_a_value_error_not_a_crash(tmp_path):
    rc, out, err = run_python("""
        try:
            twip.ModelOptions(max_steps_per_run=2**70)
        except (ValueError, TypeError) as e:
            print("RAISED", type(e).__name__, e)
        """, tmp_path)
    assert rc == 0, err
    assert "RAISED" in out


def test_discretize_zoh_refuses_an_overflowing_period(tmp_path):
    expect_exception("twip.discretize_zoh(np.eye(2), np.ones((2, 1)), 1e300)", tmp_path,
                     "ValueError", "overflows")


# ------------------------------------------------------------------ 9: the CLI's output checks

def test_run_experiment_refuses_an_empty_output_folder(tmp_path):
    study = small_study(tmp_path)
    before = set(os.listdir("/"))
    expect_exception(f"twip.run_experiment({study!r}, '', report=False)", tmp_path,
                     "ValueError", "out", "must not be empty")
    assert set(os.listdir("/")) == before


def test_to_csv_refuses_a_device_node(tmp_path):
    expect_exception("""
        r = twip.simulate('reduced', controller=twip.Controller('lqr'), duration=0.05)
        r.to_csv('/dev/null')
        """, tmp_path, "ValueError", "/dev/null", "character device")


# ------------------------------------------------------------------ 3: inputs, the one opener

def test_load_results_refuses_a_fifo_at_once(tmp_path):
    (tmp_path / "out").mkdir()
    os.mkfifo(tmp_path / "out" / "runs.csv")
    start = time.monotonic()
    expect_exception("twip.load_results('out')", tmp_path, "ValueError", "runs.csv",
                     "not a regular file (a FIFO)")
    assert time.monotonic() - start < 60


def test_robot_params_load_refuses_a_fifo(tmp_path):
    os.mkfifo(tmp_path / "robot.yaml")
    expect_exception("twip.RobotParams.load('robot.yaml')", tmp_path, "ValueError",
                     "robot.yaml", "not a regular file (a FIFO)")


def test_tampered_folder_names_the_file(tmp_path):
    study = small_study(tmp_path)
    rc, out, err = run_python(f"twip.run_experiment({study!r}, 'out', report=False)", tmp_path)
    assert rc == 0, err
    (tmp_path / "out" / "experiment.json").write_text('{"x":')
    expect_exception("twip.load_results('out')", tmp_path, "ValueError", "experiment.json",
                     "not a JSON file written by twip")
    (tmp_path / "out" / "experiment.json").write_text("{}")
    runs = (tmp_path / "out" / "runs.csv").read_text().splitlines()
    (tmp_path / "out" / "runs.csv").write_text("\n".join([runs[0], "0,1"]) + "\n")
    expect_exception("twip.load_results('out')", tmp_path, "ValueError", "runs.csv", "line 2")


# ------------------------------------------------------------------ 10: Ctrl-C in Python

def start_python(code, cwd):
    script = "import twip, numpy as np, sys\n" + textwrap.dedent(code)
    return subprocess.Popen([PYTHON, "-c", script], cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=dict(os.environ))


def interrupt_after_start(process, marker_file, signal_number=signal.SIGINT):
    """Waits until the child wrote `marker_file` (it is inside the C++ call), sends the
    signal; the seconds until it exited, and its (stdout, stderr)."""
    deadline = time.monotonic() + 60
    while not marker_file.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.5)
    sent = time.monotonic()
    process.send_signal(signal_number)
    try:
        out, err = process.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        process.kill()
        out, err = process.communicate()
        pytest.fail("the child ignored the signal for 60 s")
    return time.monotonic() - sent, out, err


def test_ctrl_c_stops_a_long_simulate_within_seconds(tmp_path):
    process = start_python("""
        open("started", "w").close()
        try:
            twip.simulate("full", controller=twip.Controller("pismc"), duration=300, x0={"pitch": 0.05})
        except KeyboardInterrupt:
            print("INTERRUPTED")
        """, tmp_path)
    seconds, out, err = interrupt_after_start(process, tmp_path / "started")
    assert "INTERRUPTED" in out, err[-2000:]
    assert seconds < 10, f"took {seconds:.1f} s after SIGINT (before: 26 s)"


def test_ctrl_c_stops_run_experiment_and_resume_finishes(tmp_path):
    (tmp_path / "sweep.yaml").write_text(
        f"name: sweep\nrobot: {source_path('models', 'paper.yaml')}\nmodels: [full]\n"
        "controllers: [{type: pismc}]\nscenarios:\n  - {name: tilt, x0: {pitch: 0.05}, duration: 20}\n"
        "sweeps:\n  - {param: scenario.x0.pitch, range: [0.01, 0.1], count: 40}\n")
    process = start_python("""
        open("started", "w").close()
        try:
            twip.run_experiment("sweep.yaml", "out", jobs=1, report=False)
        except KeyboardInterrupt:
            print("INTERRUPTED")
        """, tmp_path)
    seconds, out, err = interrupt_after_start(process, tmp_path / "started")
    assert "INTERRUPTED" in out, err[-2000:]
    assert seconds < 15, f"took {seconds:.1f} s after SIGINT"
    assert (tmp_path / "out" / "interrupted.json").exists(), os.listdir(tmp_path / "out")
    assert not (tmp_path / "out" / ".twip.lock").exists()


# ------------------------------------------------------------------ 11: bounded lists

def test_a_hundred_thousand_disturbances_are_refused_at_once(tmp_path):
    # Refused while converted: its YAML text passes the experiment file's 1 MiB (the work is
    # bounded by that size, not by the list's length; the closing note gives the time).
    expect_exception("""
        twip.simulate("reduced", controller=twip.Controller("lqr"), duration=1,
                      disturbances=[{"type": "impulse", "t": 0.5, "impulse": 0.001, "width": 0.01}] * 10**6)
        """, tmp_path, "ValueError", "disturbances", "a list of 1000000 items", "1 MiB")


def test_more_disturbances_than_a_scenario_holds_are_refused(tmp_path):
    expect_exception("""
        twip.simulate("reduced", controller=twip.Controller("lqr"), duration=1,
                      disturbances=[{"type": "impulse", "t": 0.5, "impulse": 0.001, "width": 0.01}] * 2000)
        """, tmp_path, "ValueError", "disturbances", "at most 1000")


def test_a_hundred_thousand_reference_points_are_refused_at_once(tmp_path):
    expect_exception("""
        twip.Controller("lqr", reference=[{"t": k * 1e-3, "v": 0.0} for k in range(10**5)])
        """, tmp_path, "ValueError", "reference", "a list of 100000 items", "1 MiB")


def test_more_reference_points_than_a_reference_holds_are_refused(tmp_path):
    expect_exception("""
        twip.Controller("lqr", reference=[{"t": k * 1e-3, "v": 0.0} for k in range(20000)])
        """, tmp_path, "ValueError", "reference", "at most 10000")


def test_every_class_has_its_own_repr(tmp_path):
    rc, out, err = run_python("""
        import twip._twip as m
        missing = [n for n in dir(m) if isinstance(getattr(m, n), type)
                   and not issubclass(getattr(m, n), BaseException)
                   and "__repr__" not in getattr(m, n).__dict__]
        print("MISSING", missing)
        print(repr(twip.lqr(np.zeros((2, 2)), np.eye(2), np.eye(2), np.eye(2))))
        print(repr(twip.PythonController(lambda t, e, z: [0, 0])))
        """, tmp_path)
    assert rc == 0, err
    assert "MISSING []" in out, out
    assert "twip.LqrResult(K 2x2" in out and "twip.PythonController(" in out, out


@pytest.mark.parametrize("expression", [
    "twip.lqr(np.eye(2) * 1j, np.eye(2), np.eye(2), np.eye(2))",
    "twip.lyap(np.eye(2).astype(complex), np.eye(2))",
    "twip.discretize_zoh(np.eye(2), np.ones((2, 1)) + 0.5j, 0.01)",
    "twip.ctrb_rank(np.eye(2), np.array([[1j], [0]]))",
])
def test_complex_matrices_are_refused_not_cast(tmp_path, expression):
    expect_exception(expression, tmp_path, "ValueError", "complex entries")
