"""twip.margins / twip.bode: the CLI's `twip margins` numbers from Python (the same
analyse_pairing, so equality is exact)."""
import json

import pytest

import twip
from conftest import run_cli


def test_margins_equal_the_clis_json():
    ours = twip.margins("reduced", twip.LQR(control_dt=0.01))
    cli = json.loads(run_cli("margins", "--model", "reduced", "--controller", "lqr",
                             "--control-dt", "0.01", "--json").stdout)
    # Same computation, same doubles: the JSON round trip is exact.
    assert ours["continuous"] == cli["continuous"]
    assert ours["sampled"] == cli["sampled"]
    assert ours["sampled"]["verdict"] == "stable"


def test_margins_with_a_delay_beyond_the_critical_one_are_null():
    m = twip.margins("reduced", twip.LQR(control_dt=0.01), delay=0.05)
    assert m["sampled"]["verdict"] == "unstable"
    assert m["sampled"]["per_input"] is None
    assert m["sampled"]["critical_measurement_delay_s"] is None


def test_bode_is_the_clis_csv(tmp_path):
    bode = twip.bode("reduced", twip.LQR(control_dt=0.01))
    run_cli("margins", "--model", "reduced", "--controller", "lqr", "--control-dt", "0.01",
            "--bode", str(tmp_path / "b.csv"))
    rows = (tmp_path / "b.csv").read_text().splitlines()[1:]
    sampled = [r.split(",") for r in rows if r.startswith("sampled,")]
    assert len(bode["sampled"]["omega_radps"]) == len(sampled)
    assert bode["sampled"]["re_V_R"][7] == float(sampled[7][2])


def test_bad_arguments_are_value_errors():
    with pytest.raises(ValueError, match="delay"):
        twip.margins("reduced", twip.LQR(), delay=0.01)  # continuous: no delay
    with pytest.raises(ValueError, match="about"):
        twip.margins("reduced", twip.LQR(), about={"speed": 1})


def test_periodic_loop_margins_equal_the_clis_and_bode_is_refused_by_name():
    # Sensors at different rates: an N-periodic loop (docs/control.md "Periodic loops").
    lqg = twip.Controller("lqg", control_dt=0.005, accel_period=0.01)
    ours = twip.margins("reduced", lqg)
    cli = json.loads(run_cli("margins", "--model", "reduced", "--controller", "lqg",
                             "--control-dt", "0.005", "--accel-period", "0.01", "--json").stdout)
    assert ours["sampled"] == cli["sampled"]
    assert ours["sampled"]["periodic"]["hyperperiod_steps"] == 2
    with pytest.raises(twip.InputError, match=r"twip.bode: controller: lqg: .*periodic"):
        twip.bode("reduced", lqg)
