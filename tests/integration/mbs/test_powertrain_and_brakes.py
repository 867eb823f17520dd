"""Driveline and brakes in the full model: launch, locked clutch ratio, wheel lock.

References: gearbox kinematics (crank = primary x gear x final drive x carrier speed,
vehicle.toml: 1.60 x 2.50 x 3.50 = 14.0 in first). The reference car's brakes (1250 N m,
calibrated so that at 62 % front only the rears lock, docs/calibration.md) are raised here to
2400 N m, which locks all four wheels on the 0.75-friction road (the lock window of
`calibration/calibrate.py brake-window`: the fronts lock above about 1400 N m).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fsae_mbs.drivers.open_loop import OpenLoopDriver
from fsae_mbs.mbs import Simulation, SimulationSettings
from fsae_mbs.mbs.builder import BRAKE_ZONE_RAD_PER_S
from fsae_mbs.units import RPM, G

CODES = ("fl", "fr", "rl", "rr")


def test_standing_start_in_first_gear(reference_vehicle):
    """Rev with the clutch down, release, full throttle in first, shift to second."""
    driver = OpenLoopDriver(
        throttle=([0.0, 0.5], [0.0, 1.0]),
        clutch=([0.0, 0.8, 1.1], [1.0, 1.0, 0.0]),
        gear=([0.0, 2.49, 2.5], [1, 1, 2]),
    )
    settings = SimulationSettings(end_time_s=3.2, road_friction_scale=0.75, initial_gear=1)
    result = Simulation(reference_vehicle, driver, settings).run()
    t = result["time_s"]
    parked = t < 0.75
    # at rest with the clutch down the car does not creep and the engine revs up
    assert np.max(np.abs(result["chassis_vx_m_per_s"][parked])) < 0.01
    assert np.max(np.abs(result["fx_rl_n"][parked])) < 50.0
    # from 2000 rpm idle: 4000 rpm with the 55 N m engine; the calibrated one (x 0.765) revs
    # up about 0.765 as fast, so above 3500 rpm
    assert result.at(0.75, "engine_speed_rpm") > 3500.0
    # clutch locked in first: crank speed = 14.0 x carrier (mean rear wheel) speed
    locked = (t > 1.8) & (t < 2.4)
    carrier = 0.5 * (result["spin_rl_rad_per_s"] + result["spin_rr_rad_per_s"])[locked]
    ratio = result["engine_speed_rpm"][locked] * RPM / carrier
    assert np.mean(ratio) == pytest.approx(reference_vehicle.powertrain.overall_ratio(1), rel=0.01)
    # drive force in first is proportional to the torque level: 2.0 m/s^2 was the bound with
    # the 55 N m engine, x 0.765 for the calibrated one; the mean over 1.8-2.2 s, as the
    # driveline rings after the clutch locks (a_x swings -4..+10 m/s^2: a point sample
    # at 2.0 s read 0.73 m/s^2 on a trough, the window's mean is 3.1)
    window = (t > 1.8) & (t < 2.2)
    assert np.mean(result["chassis_ax_m_per_s2"][window]) > 1.5
    assert result.final("gear") == 2
    assert result.final("speed_m_per_s") > 7.5  # 10 m/s with the 55 N m engine, x 0.765
    assert np.max(result["engine_speed_rpm"]) < reference_vehicle.powertrain.limiter_speed_rpm


def test_hard_braking_locks_every_wheel_without_chatter(reference_vehicle):
    brakes = dataclasses.replace(reference_vehicle.brakes, max_total_torque_nm=2400.0)
    car = dataclasses.replace(reference_vehicle, brakes=brakes)
    driver = OpenLoopDriver(
        brake=([0.0, 0.2, 0.4], [0.0, 0.0, 1.0]),
        clutch=([0.0, 0.2, 0.3], [0.0, 0.0, 1.0]),
        gear=2,
        stop_when=lambda s: "stopped" if s.speed_m_per_s < 0.5 else None,
    )
    settings = SimulationSettings(
        end_time_s=4.0, initial_speed_m_per_s=18.0, initial_gear=2, road_friction_scale=0.75,
        output_interval_s=0.002,
    )  # fmt: skip
    result = Simulation(car, driver, settings).run()
    assert result.metadata["stop_reason"] == "stopped"
    t = result["time_s"]
    for code in CODES:
        spin = result[f"spin_{code}_rad_per_s"]
        locked = np.flatnonzero(np.abs(spin) < 1.0)
        assert locked.size, code
        lock_time = t[locked[0]]
        assert lock_time < 0.6, code  # locks while the car still runs at speed
        assert result.at(lock_time, "speed_m_per_s") > 10.0
        after = spin[t > lock_time + 0.05]
        # held within the brakes' regularisation speed, no sign flipping step to step
        assert np.max(np.abs(after)) < BRAKE_ZONE_RAD_PER_S, code
        loud = np.abs(after) > 0.02
        flips = np.sum(np.diff(np.sign(after[loud])) != 0)
        assert flips <= 2, code
    # the stop: mean deceleration below the sliding friction of the road
    mean_decel = 18.0 / result.final("time_s")
    assert 5.0 < mean_decel < 0.75 * 2.5 * G
