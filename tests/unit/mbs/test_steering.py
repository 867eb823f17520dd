"""Steering system rate at the rack and the steering-wheel torque.

Reference: a torsional spring k at the steering wheel acts on the rack travel r = p theta
(p the rack ratio) with the rate k / p^2 (equal energy: k theta^2 / 2 = (k / p^2) r^2 / 2);
the driver holds -p F at the wheel against a force F of the tie rods on the rack (virtual
work), so in a left turn, where the aligning moments push the rack to the right (F < 0),
the torque is positive (left).
"""

from __future__ import annotations

import math

import pytest

from fsae_mbs.mbs.steering import (
    RACK_DAMPING_RATIO,
    rack_damping_n_s_per_m,
    rack_rate_n_per_m,
    steering_wheel_torque_nm,
)


def test_rack_rate_is_the_torsional_stiffness_through_the_rack_ratio_squared():
    p, k = 0.0125, 800.0
    rate = rack_rate_n_per_m(k, p)
    assert rate == pytest.approx(k / p**2)  # 5.12e6 N/m
    # the same energy for the same motion
    theta = 0.01
    assert 0.5 * rate * (p * theta) ** 2 == pytest.approx(0.5 * k * theta**2)
    with pytest.raises(ValueError, match="> 0"):
        rack_rate_n_per_m(0.0, p)


def test_rack_damping_is_the_damping_ratio_of_the_rack_mode():
    rate, mass = 5.12e6, 1.0
    c = rack_damping_n_s_per_m(rate, mass)
    assert c / (2.0 * math.sqrt(rate * mass)) == pytest.approx(RACK_DAMPING_RATIO)


def test_steering_wheel_torque_holds_the_tie_rod_force_through_the_rack_ratio():
    assert steering_wheel_torque_nm(-200.0, 0.0125) == pytest.approx(2.5)
    assert steering_wheel_torque_nm(200.0, 0.0125) == pytest.approx(-2.5)
