"""twip.simulate_many: N runs of one specification on C++ threads (src/python/simulate_many.cpp,
include/twip/experiment/run_batch.hpp). Run i must be twip.simulate of the same arguments with
its own initial state and robot, bit for bit (one pipeline, no second code path), whatever the
number of threads."""
import numpy as np
import pytest

import twip

X0 = np.array([[0, 0, 0.05, 0, 0, 0], [0, 0.2, -0.2, 0.5, 0.3, 1.0], [0, 0, 0.35, 0, 0, -0.5]])


def same_as_simulate(batch, i, model, params, controller, **keys):
    one = twip.simulate(model, params, controller, **keys)
    assert batch.status[i] == one.status and batch.n_samples[i] == len(one)
    for name in batch.columns:
        assert np.array_equal(getattr(batch, name)[i, :len(one)], getattr(one, name)), name
    for name, value in one.metrics.items():
        got = batch.metrics[name][i]
        assert (np.isnan(got) if value is None else got == value), name


@pytest.mark.parametrize("model,controller", [
    ("exact", twip.LQR()),
    ("reduced", twip.Controller("lqr", control_dt=0.001)),
    ("exact", twip.Controller("lqg", control_dt=0.005)),  # designs its Kalman filter while building
    ("reduced", twip.Controller("pismc")),      # sampled at 1 kHz by default
])
def test_each_run_is_simulate_of_its_initial_state(model, controller):
    batch = twip.simulate_many(model, controller=controller, initial_states=X0, duration=1.5, jobs=2)
    assert len(batch) == 3
    for i in range(3):
        same_as_simulate(batch, i, model, None, controller, x0=list(X0[i]), duration=1.5)


def test_each_run_is_simulate_of_its_robot_and_the_threads_do_not_matter():
    robots = [twip.RobotParams().replace(chassis_mass=m, com_height=h)
              for m, h in [(0.8, 0.1), (1.3, 0.15), (2.0, 0.2), (1.0, 0.12)]]
    keys = dict(x0=[0, 0, 0.2, 0, 0, 0], duration=1.0, slope=0.02)
    one_thread = twip.simulate_many("exact", controller=twip.LQR(), robots=robots, jobs=1, **keys)
    two = twip.simulate_many("exact", controller=twip.LQR(), robots=robots, jobs=2, **keys)
    for name in one_thread.columns:
        assert np.array_equal(getattr(one_thread, name), getattr(two, name), equal_nan=True), name
    for i, p in enumerate(robots):
        same_as_simulate(two, i, "exact", p, twip.LQR(), **keys)
    # Different robots, different runs: the robot list was applied.
    assert not np.array_equal(two.pitch[0], two.pitch[2])


def test_a_run_that_falls_ends_early_and_is_padded_with_nan():
    batch = twip.simulate_many("reduced", controller=twip.LQR(), duration=2,
                               initial_states=np.array([[0, 0, 0.1, 0, 0, 0], [0, 0, 1.5, 0, 0, 0]]))
    assert batch.status == ["ok", "fell"]
    n = batch.n_samples[1]
    assert n < batch.n_samples[0] == batch.pitch.shape[1]
    assert np.all(np.isfinite(batch.pitch[1, :n])) and np.all(np.isnan(batch.pitch[1, n:]))
    assert "fall limit" in batch.reason[1]


def test_columns_are_chosen_by_their_declared_names():
    batch = twip.simulate_many("reduced", controller=twip.LQR(), initial_states=X0[:1], duration=0.5,
                               columns=["t", "pitch"])
    assert batch.columns == ["t", "pitch"] and batch.pitch.shape == (1, 51)
    with pytest.raises(AttributeError, match="not in this result"):
        batch.v
    contact = twip.simulate_many("reduced", controller=twip.LQR(), initial_states=X0[:1], duration=0.5)
    assert "normal_force_R_N" not in contact.columns  # reduced computes no contact forces


@pytest.mark.parametrize("keys,message", [
    (dict(initial_states=np.zeros((3, 5))), "initial_states: 3 x 5: must be an N x 6 array"),
    (dict(), "give at least one of them"),
    (dict(initial_states=np.zeros((2, 6)), robots=[twip.RobotParams()] * 3), "must be as many"),
    (dict(initial_states=np.zeros((2, 6)), columns=["bogus"]), "columns: bogus: unknown column"),
    (dict(initial_states=np.zeros((2, 6)), jobs=0), "jobs: 0: must be a whole number"),
    (dict(initial_states=np.zeros((2, 6)), bogus=1), "bogus: 1: unknown keyword"),
    (dict(initial_states=np.full((1, 6), np.nan)), r"initial_states\[0\]: \[nan"),
])
def test_bad_arguments_are_input_errors_naming_the_key(keys, message):
    with pytest.raises(twip.InputError, match=message):
        twip.simulate_many("exact", controller=twip.LQR(), **keys)


def test_a_python_law_is_refused_by_name():
    with pytest.raises(twip.InputError, match="built-in controllers"):
        twip.simulate_many("exact", controller=lambda t, e, z: [0, 0], initial_states=X0)


def test_an_impossible_design_is_the_input_error_of_simulate():
    motorless = twip.RobotParams().replace(motor_torque_constant=0.0)  # uncontrollable
    with pytest.raises(twip.InputError) as many:
        twip.simulate_many("reduced", controller=twip.LQR(), robots=[twip.RobotParams(), motorless],
                           x0=list(X0[0]))
    with pytest.raises(twip.InputError) as one:
        twip.simulate("reduced", motorless, twip.LQR(), x0=list(X0[0]))
    assert str(many.value).replace("simulate_many", "simulate") == str(one.value)
