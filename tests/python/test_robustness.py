"""twip.roa_rays / roa_slice / roa_certify / robust_margin: `twip roa` and `twip robustness` from Python,
through the same library calls, so the numbers equal the CLI's exactly."""
import json

import numpy as np
import pytest

import twip
from conftest import run_cli


def test_ray_limits_equal_the_clis():
    ours = twip.roa_rays("exact", twip.LQR(saturation=12), [{"pitch": 1, "pitch_rate": -3}, {"v": 1}],
                         jobs=2)
    cli = json.loads(run_cli("roa", "--model", "exact", "--controller", "lqr", "--saturation", "12",
                             "--ray", "pitch=1,pitch_rate=-3", "--ray", "v=1", "--json").stdout)
    assert ours.shape == (2, 2)
    for row, ray in zip(ours, cli["rays"]):
        assert row[0] == ray["largest_recovered"]
        assert row[1] == ray["smallest_failed"]


def test_slice_is_an_array_map_with_its_boundary():
    s = twip.roa_slice("exact", twip.LQR(saturation=12), box=[-0.3, 0.3, -3, 3], n=5, rays=4)
    assert s["recovered"].shape == (5, 5)
    assert s["recovered"][2, 2] == 1  # the origin recovers
    assert s["boundary"].shape == (4, 2)


def test_certificate_equals_the_clis():
    # One scaling and a small budget: the same branch and bound as `twip roa --certify`.
    rays = [{"pitch": 1}, {"pitch": 1, "pitch_rate": -3}]
    scale = {"s": 0.3, "v": 0.3, "pitch": 0.1, "pitch_rate": 1}
    ours = twip.roa_certify("exact", twip.LQR(saturation=12), rays,
                            scale=[scale[k] for k in ("s", "v", "pitch", "pitch_rate")], boxes=500)
    cli = json.loads(run_cli("roa", "--model", "exact", "--controller", "lqr", "--saturation", "12",
                             "--ray", "pitch=1", "--ray", "pitch=1,pitch_rate=-3", "--certify",
                             "--certify-scale", "s=0.3,v=0.3,pitch=0.1,pitch_rate=1",
                             "--certify-boxes", "500", "--json", "--jobs", "1").stdout)["certificate"]
    assert ours["proven"] and ours["level"] > 0
    assert ours["level"] == cli["level"]
    assert ours["boxes"] == cli["boxes"]
    assert ours["rejected_level"] == cli["rejected_level"]
    assert [r["certified_extent"] for r in cli["rays"]] == list(ours["extents"])
    assert np.array_equal(ours["P"], np.array(cli["P"]))
    with pytest.raises(ValueError, match="pismc"):
        twip.roa_certify("exact", twip.PISMC(saturation=12), rays)
    with pytest.raises(ValueError, match="rays"):
        twip.roa_certify("exact", twip.LQR(saturation=12), [{"heading": 1}])


def test_sampled_certificate_equals_the_clis():
    # The controller's control_dt makes it the sampled loop's certificate (V from sample to
    # sample); two threads give the one thread's numbers.
    ours = twip.roa_certify("exact", twip.LQR(saturation=12, control_dt=0.005), [{"pitch": 1}],
                            scale=[0.3, 0.3, 0.1, 1], boxes=500, jobs=2)
    cli = json.loads(run_cli("roa", "--model", "exact", "--controller", "lqr", "--saturation", "12",
                             "--control-dt", "0.005", "--ray", "pitch=1", "--certify",
                             "--certify-scale", "s=0.3,v=0.3,pitch=0.1,pitch_rate=1",
                             "--certify-boxes", "500", "--json", "--jobs", "1").stdout)["certificate"]
    continuous = twip.roa_certify("exact", twip.LQR(saturation=12), [{"pitch": 1}],
                                  scale=[0.3, 0.3, 0.1, 1], boxes=500)
    assert ours["proven"] and ours["level"] == cli["level"]
    assert ours["extents"][0] == cli["rays"][0]["certified_extent"]
    assert not np.array_equal(ours["P"], continuous["P"])  # the Stein equation's P
    with pytest.raises(ValueError, match="not stable"):
        twip.roa_certify("exact", twip.LQR(saturation=12, control_dt=0.03), [{"pitch": 1}])


def test_robust_margin_equals_the_clis():
    ours = twip.robust_margin(twip.LQR(), "com_height=0.07..0.57")
    cli = json.loads(run_cli("robustness", "--model", "exact", "--controller", "lqr",
                             "--vary", "com_height=0.07..0.57", "--json").stdout)
    assert ours["upper"] == cli["continuous"]["upper"]
    assert ours["lower"] == cli["continuous"]["lower"]
    assert np.allclose(ours["point"], [cli["continuous"]["destabilising_point"]["com_height"]], rtol=0, atol=0)


@pytest.mark.parametrize("kind,cli_keys,keys,section", [
    ("pismc", ["--boundary-layer", "0.5"], {"boundary_layer": 0.5}, "continuous"),
    ("lqg", ["--control-dt", "0.005"], {"control_dt": 0.005}, "sampled"),
])
def test_robust_margin_of_a_controller_with_a_state_equals_the_clis(kind, cli_keys, keys, section):
    # pismc (boundary layer: its integral state is in the loop) certified on the continuous
    # loop; lqg runs only sampled: its sampled loop's bounds, the lower by the Stein test.
    ours = twip.robust_margin(twip.Controller(kind, **keys), "com_height=0.07..0.57")
    cli = json.loads(run_cli("robustness", "--model", "exact", "--controller", kind, *cli_keys,
                             "--vary", "com_height=0.07..0.57", "--json").stdout)
    assert ours["upper"] == cli[section]["upper"]
    assert ours["lower"] == cli[section]["lower"]
    assert ours["upper"] - ours["lower"] <= 0.01 * ours["upper"]
    assert ours["point"][0] == cli[section]["destabilising_point"]["com_height"]


def test_roa_volume_equals_the_clis():
    ours = twip.roa_volume("exact", twip.LQR(saturation=12), box={"pitch": 0.3, "pitch_rate": 3},
                           samples=24, seed=5, jobs=2)
    cli = json.loads(run_cli("roa", "--model", "exact", "--controller", "lqr", "--saturation", "12",
                             "--ray", "pitch=1", "--box", "pitch=0.3,pitch_rate=3",
                             "--samples", "24", "--seed", "5", "--json").stdout)["volume"]
    assert ours["samples"] == 24 and ours["recovered"] == cli["recovered"]
    assert ours["fraction"] == cli["fraction"]
    assert list(ours["fraction_interval"]) == cli["fraction_interval"]
    assert ours["volume"] == cli["volume"] and list(ours["volume_interval"]) == cli["volume_interval"]
    assert ours["box_volume"] == pytest.approx(0.6 * 6, rel=1e-15)  # 2 * 0.3 rad by 2 * 3 rad/s
    assert 0 < ours["recovered"] < 24  # the box holds both recovering and falling states


def test_bad_arguments_are_value_errors():
    with pytest.raises(ValueError, match="vary"):
        twip.robust_margin(twip.LQR(), "chassis_mas=±20%")
    with pytest.raises(ValueError, match="box"):
        twip.roa_volume("exact", twip.LQR(), box={"pitch": -0.1})
    with pytest.raises(ValueError, match="rays"):
        twip.roa_rays("exact", twip.LQR(), [{"yaw": 1}])


def test_plot_writes_the_figures_and_their_data(tmp_path):
    box = tmp_path / "box.png"
    run_cli("robustness", "--model", "exact", "--controller", "lqr", "--vary", "com_height=0.07..0.57",
            "--plot", str(box), "--json")
    assert box.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    data = json.loads((tmp_path / "box.png.json").read_text())["continuous"]
    rate_map = data["rate_map"]
    assert len(rate_map["axes"][0]) == 201 and rate_map["scale"] == pytest.approx(1.5 * data["upper"])
    # the map runs from the nominal (stable) to 1.5 times the destabilising deviation (unstable)
    assert rate_map["axes"][0][0] == pytest.approx(0.07) and rate_map["rate"][0] < 0 < rate_map["rate"][-1]
    assert not (tmp_path / "box.png.log").exists()  # kept only when the script fails
    sl = tmp_path / "slice.png"
    run_cli("roa", "--model", "exact", "--controller", "lqr", "--saturation", "12", "--ray", "pitch=1",
            "--slice", "pitch,pitch_rate", "--slice-grid", "5", "--slice-rays", "4", "--plot", str(sl))
    assert sl.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    no_slice = run_cli("roa", "--model", "exact", "--controller", "lqr", "--plot", str(sl), check=False)
    assert no_slice.returncode == 2 and "--slice" in no_slice.stderr
