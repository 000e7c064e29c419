"""FourBar: loop closure by geometry (independent of the solver), the CLI's analyze document,
the crank schedule checked by forward analysis."""

import math

import numpy as np
import pytest

import limbkit
from limbkit.fourbar import FourBar


def test_defaults_are_table5_and_units_are_accepted():
    a = FourBar()
    d = a.dimensions
    b = FourBar(f"{d['r1'] * 1000} mm", d["r2"], d["r3"], d["rb"], f"{math.degrees(d['theta0'])} deg")
    for k, v in d.items():
        assert b.dimensions[k] == pytest.approx(v, rel=1e-12)


def test_analyze_closes_the_loop():
    fb = FourBar()
    d = fb.dimensions
    th = np.linspace(-np.pi, np.pi, 73)
    out = fb.analyze(theta1=th)
    for k in ("theta1", "theta2", "theta3", "mu", "knee_angle", "velocity_ratio", "torque_ratio"):
        assert out[k].shape == th.shape and out[k].dtype == np.float64
    assert out["assembles"].dtype == np.bool_
    ok = out["assembles"]
    assert ok.any()
    # A = r1 e^{i th1}; B = A + r2 e^{i th2}; C = rb e^{i th0}; |B - C| = r3 and B - C along th3
    a = d["r1"] * np.exp(1j * th[ok])
    b = a + d["r2"] * np.exp(1j * out["theta2"][ok])
    c = d["rb"] * np.exp(1j * d["theta0"])
    np.testing.assert_allclose(np.abs(b - c), d["r3"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.angle((b - c) * np.exp(-1j * out["theta3"][ok])), 0, atol=1e-9)
    assert np.isnan(out["theta2"][~ok]).all()
    assert "knee_torque" not in out
    with_t = fb.analyze(theta1=th, input_torque="39.35 N m")
    np.testing.assert_allclose(with_t["knee_torque"][ok], 39.35 * with_t["torque_ratio"][ok])


def test_report_equals_cli(cli):
    doc = cli("fourbar", "analyze", "--format", "json")
    assert FourBar().report() == doc


def test_report_with_options_equals_cli(cli):
    doc = cli("fourbar", "analyze", "--r1", "28mm", "--branch", "minus", "--theta1", "0,30deg,1.2rad",
              "--input-torque", "39.35Nm", "--format", "json")
    ours = FourBar(r1="28 mm", branch="minus").report(theta1=[0.0, math.radians(30), 1.2], input_torque="39.35 N m")
    assert ours == doc


def test_bad_linkage_is_input_error():
    with pytest.raises(limbkit.InputError):
        FourBar(r1=-0.03)
    with pytest.raises(limbkit.InputError, match="branch"):
        FourBar(branch="sideways")
    with pytest.raises(limbkit.InputError, match="r2"):
        FourBar(r2="3 parsecs")


def test_schedule_follows_the_knee():
    fb = FourBar(knee_flexion="cw")
    a = fb.analyze()
    ok = a["assembles"]
    lo, hi = np.nanmin(a["knee_angle"][ok]), np.nanmax(a["knee_angle"][ok])
    t = np.arange(100) / 100
    mid, amp = 0.5 * (lo + hi), 0.4 * (hi - lo)
    knee = mid + amp * np.sin(2 * np.pi * t)
    s = fb.schedule(knee, period=1.2)
    assert s["theta1_rad"].shape == (100,)
    assert s["rom_error_max_rad"] == 0.0  # inside the swing: nothing clipped
    # forward analysis at the schedule's crank angles gives the knee target back
    back = fb.analyze(theta1=s["theta1_rad"])["knee_angle"]
    np.testing.assert_allclose(back, knee, rtol=0, atol=1e-9)
    with pytest.raises(limbkit.InputError):
        fb.schedule([0.1, 0.2])
