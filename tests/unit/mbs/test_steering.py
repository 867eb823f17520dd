"""Rack force and steering-wheel torque.

Reference: a two-force tie rod in tension pulls the rack towards its outer end; with a
rigid column the driver holds -p F at the wheel (p the rack travel per steering-wheel
angle), so in a left turn, where the aligning moments push the rack back to the right,
the torque is positive (left) and grows with the cornering.
"""

from __future__ import annotations

import pytest

from fsae_mbs.mbs.steering import rack_force_n, steering_wheel_torque_nm


def test_rack_force_sums_the_tie_rods_along_the_rack():
    left_out, right_out = (0.0, 1.0, 0.0), (0.0, -1.0, 0.0)
    # left rod in compression (-100 N) and right rod in tension (+100 N): both push -y
    assert rack_force_n([-100.0, 100.0], [left_out, right_out], (0.0, 1.0, 0.0)) == -200.0
    tilted = (0.6, 0.8, 0.0)
    assert rack_force_n([50.0], [tilted], (0.0, 1.0, 0.0)) == pytest.approx(40.0)
    assert steering_wheel_torque_nm(-200.0, 0.0125) == pytest.approx(2.5)
