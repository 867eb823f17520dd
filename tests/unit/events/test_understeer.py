"""K_us of a step-steer series by steering-wheel angle (the procedure) and by road wheel.

Reference: delta_p = l / R + K_us a_y / g at constant speed, so K_us = d delta / d(a_y/g)
- l g / v^2; the procedure takes delta_p = tau_s x steering-wheel angle.
"""

from __future__ import annotations

import numpy as np
import pytest

from fsae_mbs.events.understeer import understeer_by_steering_wheel
from fsae_mbs.units import G

WHEELBASE_M = 1.55
SPEED = 50.0 / 3.6


def _series(k_us_road, compliance_rad_per_g, tau_s=0.18):
    """Steady states of a car whose steering gives way by ``compliance`` per g."""
    ay = np.linspace(0.1, 1.0, 8) * G
    road = WHEELBASE_M * ay / SPEED**2 + k_us_road * ay / G
    wheel = (road + compliance_rad_per_g * ay / G) / tau_s
    return wheel, ay, road


def test_gradients_by_steering_wheel_and_by_road_wheel():
    wheel, ay, road = _series(k_us_road=0.002, compliance_rad_per_g=0.04)
    out = understeer_by_steering_wheel(
        wheel, ay, np.full(ay.size, SPEED), 0.18, WHEELBASE_M, road_wheel_rad=road
    )
    assert out["k_us_rad_per_g"] == pytest.approx(0.042, abs=1e-9)
    assert out["k_us_road_wheel_rad_per_g"] == pytest.approx(0.002, abs=1e-9)
    assert out["slope_rad_per_g"] == pytest.approx(0.042 + WHEELBASE_M * G / SPEED**2)
    assert out["tau_s"] == 0.18
    without = understeer_by_steering_wheel(wheel, ay, np.full(ay.size, SPEED), 0.18, WHEELBASE_M)
    assert without["k_us_road_wheel_rad_per_g"] is None


def test_bad_input_is_refused():
    wheel, ay, _ = _series(0.0, 0.0)
    with pytest.raises(ValueError, match="tau_s"):
        understeer_by_steering_wheel(wheel, ay, np.full(ay.size, SPEED), 0.0, WHEELBASE_M)
    with pytest.raises(ValueError, match="per point"):
        understeer_by_steering_wheel(wheel, ay[:-1], np.full(ay.size, SPEED), 0.18, WHEELBASE_M)
