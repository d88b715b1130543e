"""twip.roa_rays / roa_slice / robust_margin: `twip roa` and `twip robustness` from Python,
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


def test_robust_margin_equals_the_clis():
    ours = twip.robust_margin(twip.LQR(), "com_height=0.07..0.57")
    cli = json.loads(run_cli("robustness", "--model", "exact", "--controller", "lqr",
                             "--vary", "com_height=0.07..0.57", "--json").stdout)
    assert ours["upper"] == cli["continuous"]["upper"]
    assert ours["lower"] == cli["continuous"]["lower"]
    assert np.allclose(ours["point"], [cli["continuous"]["destabilising_point"]["com_height"]], rtol=0, atol=0)


def test_bad_arguments_are_value_errors():
    with pytest.raises(ValueError, match="vary"):
        twip.robust_margin(twip.LQR(), "chassis_mas=±20%")
    with pytest.raises(ValueError, match="rays"):
        twip.roa_rays("exact", twip.LQR(), [{"yaw": 1}])
