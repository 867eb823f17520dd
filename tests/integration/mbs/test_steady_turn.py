"""A steady turn at constant speed: lateral acceleration equals v^2 / R of the path driven.

Reference: circular-motion kinematics of the centre of mass (R from a least-squares circle
through the path), and the direction of load transfer and roll in a left turn.
"""

from __future__ import annotations

import numpy as np
import pytest

from fsae_mbs.mbs import Simulation, SimulationSettings


def _circle_radius(x, y):
    """Least-squares circle through the points (Kasa fit), m."""
    a = np.column_stack([x, y, np.ones_like(x)])
    b = x**2 + y**2
    cx, cy, c = np.linalg.lstsq(a, b, rcond=None)[0]
    return float(np.sqrt(c + (cx / 2) ** 2 + (cy / 2) ** 2))


def test_steady_turn_lateral_acceleration_is_v2_over_r(reference_vehicle, speed_hold):
    speed = 12.0
    steer = lambda t: 0.45 * min(t / 1.0, 1.0)  # noqa: E731 - ramp to 0.45 rad in 1 s
    driver = speed_hold(speed, steering_wheel_rad=steer, gear=2)
    settings = SimulationSettings(
        end_time_s=6.0, initial_speed_m_per_s=speed, initial_gear=2, output_interval_s=0.02
    )
    result = Simulation(reference_vehicle, driver, settings).run()
    steady = result.window(4.0, 6.0)
    v = steady["speed_m_per_s"]
    assert np.ptp(v) < 0.05 and np.mean(v) == pytest.approx(speed, abs=0.1)
    radius = _circle_radius(steady["chassis_x_m"], steady["chassis_y_m"])
    ay = np.mean(steady["chassis_ay_m_per_s2"])
    assert 5.0 < ay < 20.0  # a real turn, left (positive)
    expected = np.mean(v) ** 2 / radius
    # chassis-axis a_y sees the centripetal acceleration through the side-slip angle
    beta = np.radians(np.mean(steady["side_slip_deg"]))
    assert ay == pytest.approx(expected * np.cos(beta), rel=0.01)
    assert np.radians(np.mean(steady["yaw_rate_deg_per_s"])) == pytest.approx(
        np.mean(v) / radius, rel=0.01
    )
    # load moves to the outside (right) wheels and the body rolls to the right (+x roll)
    assert np.mean(steady["fz_fr_n"]) > np.mean(steady["fz_fl_n"]) + 100.0
    assert np.mean(steady["fz_rr_n"]) > np.mean(steady["fz_rl_n"]) + 100.0
    assert np.mean(steady["chassis_roll_deg"]) > 0.3
    assert np.mean(steady["arb_torque_front_nm"]) != 0.0
    # the aligning moments push the rack back: the driver holds a left (+) torque that
    # balances the tie-rod forces on the rack (-p F), a few N m at this lateral acceleration
    torque = np.mean(steady["steering_wheel_torque_nm"])
    assert 1.0 < torque < 30.0
