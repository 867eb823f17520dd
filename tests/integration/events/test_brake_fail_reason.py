"""The brake test's FAIL names why the wheels that did not lock rolled: their axle's brake
torque at full pedal, from the vehicle's [brakes] and the set-up's balance. On the tests'
bicycle plant (tests/plant_backend.py)."""

from __future__ import annotations

from plant_backend import PlantBackend
from support import REFERENCE_CAR

from fsae_mbs import load_vehicle
from fsae_mbs.events.registry import run_event
from fsae_mbs.result import Status


def test_the_brake_fail_names_the_rolling_axles_brake_torque():
    """Guards the reason text: it named the wheels only. 30 % front balance of the
    reference car's 1250 N m (vehicle.toml [brakes]) is 375 N m on the front axle; on
    the plant (600 N m in all) the rears lock and the fronts roll to the stop."""
    vehicle = load_vehicle(REFERENCE_CAR)
    car = vehicle.with_setup(vehicle.setup.with_values({"brake_balance_front": 0.30}))
    outcome = run_event("brake", car, quick=True, backend=PlantBackend(brake_torque_nm=600.0))
    assert outcome.status is Status.FAILED
    assert outcome.reason.startswith("not every wheel locked (fl, fr did not): at full pedal")
    assert "the front axle gets 375 N m of brake torque" in outcome.reason
    assert "brake_balance_front 0.30 of [brakes] max_total_torque_nm 1250 N m" in outcome.reason
    assert "rear axle" not in outcome.reason  # the rears locked
