"""Anti-roll bar lever, heave spring and differential type act as their physics says.

References: the source model (docs/fsae_reference.md, Anti-roll bars: the anti-roll
rocker height is the bar's lever length, a longer one is softer: rate (pick-up radius /
h)^2); the bar rate G pi d^4 / 32 L; a third spring between the rockers stiffens heave
only; a spool turns both rear wheels alike and splits the torque as the tyres demand; a
limited-slip unit's packs, while slipping, make the wheel torques differ by twice its
locking torque (fsae_mbs/vehicle/differential.py).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fsae_mbs.mbs import Simulation, SimulationSettings, arb_coupling_rate, solve_static
from fsae_mbs.vehicle.differential import Differential


def _turn(vehicle, driver_cls, end=4.0):
    steer = lambda t: 0.45 * min(t / 1.0, 1.0)  # noqa: E731
    settings = SimulationSettings(end_time_s=end, initial_speed_m_per_s=12.0, initial_gear=2)
    return Simulation(vehicle, driver_cls(12.0, steering_wheel_rad=steer), settings).run()


def test_arb_rate_follows_bar_and_lever(reference_vehicle):
    bar = reference_vehicle.front.arb.torsional_rate_nm_per_rad
    assert bar == pytest.approx(80e9 * np.pi * 0.008**4 / (32 * 0.200))  # steel bar, 8 x 200 mm
    base = arb_coupling_rate(reference_vehicle, "front")
    # pick-up radius 55.0 mm (front table) over the 50 mm baseline lever
    assert base == pytest.approx(bar * (0.0550 / 0.050) ** 2 / 4.0, rel=2e-3)
    longer = reference_vehicle.with_setup(
        reference_vehicle.setup.with_values({"front.arb_rocker_lever_m": 0.075})
    )
    assert arb_coupling_rate(longer, "front") == pytest.approx(base / 1.5**2, rel=1e-6)


@pytest.mark.slow  # two turns on the full model
def test_shorter_arb_lever_reduces_roll(reference_vehicle, speed_hold):
    stiff = reference_vehicle.with_setup(
        reference_vehicle.setup.with_values(
            {"front.arb_rocker_lever_m": 0.025, "rear.arb_rocker_lever_m": 0.025}
        )
    )
    soft_roll = np.mean(_turn(reference_vehicle, speed_hold).window(3.0, 4.0)["chassis_roll_deg"])
    stiff_run = _turn(stiff, speed_hold).window(3.0, 4.0)
    assert np.mean(stiff_run["chassis_roll_deg"]) < 0.9 * soft_roll
    assert abs(np.mean(stiff_run["arb_torque_front_nm"])) > 0.0


def test_heave_spring_stiffens_heave_only(reference_vehicle):
    front = dataclasses.replace(reference_vehicle.front, heave_spring_rate_n_per_m=50_000.0)
    third = dataclasses.replace(reference_vehicle, front=front)
    base = solve_static(reference_vehicle, speed_m_per_s=20.0)
    stiff = solve_static(third, speed_m_per_s=20.0)
    # downforce compresses both front corners alike: the third spring takes part of it
    assert stiff.wheels["fl"]["wheel_travel_mm"] < 0.8 * base.wheels["fl"]["wheel_travel_mm"]
    assert stiff.wheels["rl"]["wheel_travel_mm"] == pytest.approx(
        base.wheels["rl"]["wheel_travel_mm"], rel=0.05
    )
    # at rest (design position) it carries no load: the design stays the static position
    parked = solve_static(third)
    assert abs(parked.wheels["fl"]["wheel_travel_mm"]) < 1e-3


@pytest.mark.slow  # turns on the full model
def test_spool_and_limited_slip_in_a_turn(reference_vehicle, speed_hold):
    lsd = _turn(reference_vehicle, speed_hold, end=3.0).window(2.5, 3.0)
    slip = lsd["spin_rr_rad_per_s"] - lsd["spin_rl_rad_per_s"]
    assert np.all(slip > 0.5)  # the outer (right) wheel runs faster
    torque_in = lsd["drive_torque_rl_nm"] + lsd["drive_torque_rr_nm"]
    locking = Differential.from_powertrain(reference_vehicle.powertrain).capacity_nm(torque_in)
    difference = lsd["drive_torque_rl_nm"] - lsd["drive_torque_rr_nm"]  # slow minus fast
    np.testing.assert_allclose(difference, 2.0 * locking, rtol=0.05)
    powertrain = dataclasses.replace(reference_vehicle.powertrain, differential="spool")
    spool = _turn(dataclasses.replace(reference_vehicle, powertrain=powertrain), speed_hold, 3.0)
    steady = spool.window(2.5, 3.0)
    np.testing.assert_allclose(steady["spin_rl_rad_per_s"], steady["spin_rr_rad_per_s"], atol=1e-6)
    # the spool's reaction is the split the tyres demand: in steady spin R (Fx_rl - Fx_rr),
    # R the loaded radius (the rolling resistance's moments make up the 0.5 % left)
    radius = float(reference_vehicle.rear.hardpoints["wheel_center"].position[2])
    demanded = radius * (steady["fx_rl_n"] - steady["fx_rr_n"])
    locked = steady["drive_torque_rl_nm"] - steady["drive_torque_rr_nm"]
    np.testing.assert_allclose(locked, demanded, rtol=0.02)
    assert np.all(locked > 100.0)  # the inner (left) wheel drives, the outer brakes
