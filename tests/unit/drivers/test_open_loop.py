"""Open-loop driver: constants, functions and tables of time; end conditions."""

from __future__ import annotations

import pytest

from fsae_mbs.drivers.interface import DriverInputs, VehicleState
from fsae_mbs.drivers.open_loop import OpenLoopDriver
from fsae_mbs.errors import InputError


def _state(t, speed=10.0):
    return VehicleState(t, 0.0, 0.0, 0.0, speed, 0.0, 0.0, 0.0, 0.0, 0.0, 3000.0, 1)


def test_signals_constant_function_table():
    driver = OpenLoopDriver(
        steering_wheel_rad=([0.0, 1.0, 2.0], [0.0, 0.0, 0.4]),
        throttle=lambda t: 0.5 * t,
        brake=0.2,
        gear=([0.0, 1.0], [1, 2]),
    )
    inputs = driver.synchronize(_state(1.5))
    assert isinstance(inputs, DriverInputs)
    assert inputs.steering_wheel_rad == pytest.approx(0.2)  # linear between rows
    assert inputs.throttle == pytest.approx(0.75)
    assert inputs.brake == 0.2
    assert inputs.gear == 2
    assert driver.inputs_at(5.0).steering_wheel_rad == pytest.approx(0.4)  # held beyond end
    assert driver.inputs_at(-1.0).steering_wheel_rad == 0.0


def test_end_time_and_stop_condition():
    driver = OpenLoopDriver(end_time_s=2.0)
    driver.synchronize(_state(1.0))
    assert driver.finished() is None
    driver.synchronize(_state(2.0))
    assert driver.finished() == "end_time"
    slow = OpenLoopDriver(stop_when=lambda s: "stopped" if s.speed_m_per_s < 1.0 else None)
    slow.synchronize(_state(0.5, speed=0.5))
    assert slow.finished() == "stopped"


@pytest.mark.parametrize("table", [([0.0, 1.0], [1.0]), ([1.0, 0.0], [0.0, 1.0]), "fast", ([], [])])
def test_bad_tables(table):
    with pytest.raises(InputError, match="throttle"):
        OpenLoopDriver(throttle=table)
