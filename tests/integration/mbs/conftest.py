"""Shared helpers of the multibody integration tests."""

from __future__ import annotations

import pytest

from fsae_mbs.drivers.interface import DriverInputs


class SpeedHoldDriver:
    """Constant steering-wheel angle; throttle by a PI loop on speed (test helper).

    Parameters
    ----------
    target_m_per_s : float
    steering_wheel_rad : float or callable of time
    gear : int
    end_time_s : float
    """

    def __init__(self, target_m_per_s, steering_wheel_rad=0.0, gear=2, end_time_s=None):
        self.target = target_m_per_s
        self.steer = steering_wheel_rad if callable(steering_wheel_rad) else (
            lambda t, s=steering_wheel_rad: s
        )  # fmt: skip
        self.gear = gear
        self.end_time_s = end_time_s
        self.integral = 0.0
        self.last_t = None
        self.reason = None

    def synchronize(self, state):
        dt = 0.0 if self.last_t is None else state.time_s - self.last_t
        self.last_t = state.time_s
        error = self.target - state.speed_m_per_s
        self.integral += error * dt
        throttle = min(max(0.25 + 0.6 * error + 0.5 * self.integral, 0.0), 1.0)
        if self.end_time_s is not None and state.time_s >= self.end_time_s:
            self.reason = "end_time"
        return DriverInputs(
            steering_wheel_rad=self.steer(state.time_s), throttle=throttle, gear=self.gear
        )

    def finished(self):
        return self.reason


@pytest.fixture(scope="session")
def speed_hold():
    return SpeedHoldDriver
