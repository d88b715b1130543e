"""linearize, trim and the SLICOT design functions against the CLI and the equations."""
import json

import numpy as np
import pytest

import twip
from conftest import run_cli

PAPER_POLES = [-1, -9, -50, -80, -100, -150]


def test_linearize_json_is_the_clis_byte_for_byte():
    for model in ("paper", "reduced", "exact", "full"):
        lin = twip.linearize(model)
        cli = run_cli("linearize", "--model", model, "--json").stdout
        assert lin.json() + "\n" == cli
        A, B = lin
        assert A.shape == (6, 6) and B.shape == (6, 2)
        assert lin.state_names == ["s", "v", "pitch", "pitch_rate", "heading", "heading_rate"]
        assert lin.input_names == ["V_R", "V_L"]
        assert lin.trim is None


def test_linearize_about_an_operating_point_equals_the_clis_exactly():
    lin = twip.linearize("full", about={"slope": 0.05, "v": 0.3})
    cli = json.loads(run_cli("linearize", "--model", "full", "--about", "v=0.3,slope=0.05",
                             "--json").stdout)
    # JSON numbers round-trip doubles exactly: equality, not a tolerance.
    assert lin.A.tolist() == cli["A"] and lin.B.tolist() == cli["B"]
    assert lin.trim.y.tolist() == [cli["trim"]["state"][n] for n in twip.state_names()]
    assert lin.trim.u.tolist() == [cli["trim"]["input"][n] for n in twip.input_names()]
    # A Trim is an operating point too.
    again = twip.linearize("full", about=lin.trim)
    assert np.array_equal(again.A, lin.A)


def test_trim_holds_the_robot_on_a_slope():
    slope = 0.05
    trim = twip.trim("paper", slope=slope)
    assert trim.residual <= 1e-12  # find_trim's convergence criterion
    # Static balance on a slope (docs/models.md "Trim"): the chassis leans uphill, the wheels
    # push against gravity's pull, equal voltages on a straight line.
    assert trim.y[2] > 0 and trim.u[0] == pytest.approx(trim.u[1], rel=1e-12)
    cli = json.loads(run_cli("trim", "--model", "paper", "--slope", str(slope), "--json").stdout)
    assert trim.u.tolist() == [cli["input"]["V_R"], cli["input"]["V_L"]]
    with pytest.raises(ValueError, match=r"twip.trim: operating point: .*slope"):
        twip.trim("paper", slope=0.05, heading_rate=1.0)  # no steady turn on a slope


def test_place_and_place_decoupled_put_the_poles_where_asked():
    A, B = twip.linearize("paper")
    K = twip.place_decoupled(A, B, PAPER_POLES[:4], PAPER_POLES[4:])
    # Eigenvalues of the 6x6 closed loop: SB01BD places them to ~1e-9 relative on this
    # model (condition of the eigenvalues ~1e4 times eps ||A - BK||).
    assert np.sort(np.linalg.eigvals(A - B @ K).real) == pytest.approx(sorted(PAPER_POLES), rel=1e-6)
    poles = [-2 + 1j, -2 - 1j, -5, -6, -7, -8]
    K2 = twip.place(A, B, poles)
    got = np.linalg.eigvals(A - B @ K2)
    assert sorted(got, key=lambda p: (p.real, p.imag)) == pytest.approx(
        sorted(poles, key=lambda p: (p.real, p.imag)), rel=1e-6)
    # The built-in pole placement designs the same K from the same linearization.
    assert np.array_equal(twip.PolePlacement().gain("paper"), K)


def test_lqr_solves_the_riccati_equation_and_lyap_the_lyapunov_equation():
    A, B = twip.linearize("paper")
    Q = np.diag([400, 4, 100, 1, 100, 1.0])
    R = np.diag([1 / 144, 1 / 144])
    K, P, poles = twip.lqr(A, B, Q, R)
    residual = A.T @ P + P @ A - P @ B @ np.linalg.solve(R, B.T @ P) + Q
    # Relative to the largest term (||P B R^-1 B^T P||): SB02OD's backward error ~1e-12.
    assert np.abs(residual).max() <= 1e-8 * np.abs(P @ B @ np.linalg.solve(R, B.T @ P)).max()
    assert np.allclose(K, np.linalg.solve(R, B.T @ P), rtol=1e-10, atol=0)
    assert np.all(poles.real < 0)
    assert np.array_equal(twip.LQR().gain("paper"), K)
    lyap = twip.lyap(A - B @ K, np.eye(6))
    assert lyap.positive_definite and lyap.relative_residual < 1e-10
    assert twip.ctrb_rank(A, B) == 6
    assert twip.ctrb_rank(A, np.zeros((6, 2))) == 0


def test_bad_design_inputs_raise_with_messages():
    A, B = twip.linearize("paper")
    with pytest.raises(ValueError, match="poles"):
        twip.place(A, B, [-1, -2])
    with pytest.raises(ValueError, match="symmetric"):
        twip.lqr(A, B, np.triu(np.ones((6, 6))), np.eye(2))
    with pytest.raises(ValueError, match="twip.linearize: model: nope: unknown model; expected"):
        twip.linearize("nope")
    with pytest.raises(ValueError, match="about: speed: unknown key"):
        twip.linearize("paper", about={"speed": 1})
    with pytest.raises(ValueError, match=r"twip.LQR: Q: \[1, 1, 1, 1, 1\]: needs 6 numbers"):
        twip.LQR(Q=[1, 1, 1, 1, 1])
    with pytest.raises(ValueError, match=r"twip.LQR: R\[1\]: -1: LQR input weights must be > 0"):
        twip.LQR(R=[1, -1])
    with pytest.raises(ValueError, match="twip.ModelOptions: accuracy: 2: must be in"):
        twip.ModelOptions(accuracy=2)
