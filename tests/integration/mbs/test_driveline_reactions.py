"""Reactions of the engine crank on the chassis, and the driveline losses on the wheel side.

References: angular momentum of the rotors spinning in the chassis about its y axis in the
wheels' sense (docs/model.md, Driveline reactions). In a free rev (clutch open) the crank
takes the whole engine torque, J_e dw/dt = T_e (the driveline efficiency of 0.80 belongs
to the torque reaching the wheels, not to the crank), and its reaction -T_e about y
lifts the nose: the front axle unloads by T_e / l (l the wheelbase). In a steady left turn
(yaw rate r) the spinning crank's gyroscopic moment J_e w_e r about +x rolls the car to the
right: the lateral load transfer grows by that moment.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fsae_mbs.drivers.open_loop import OpenLoopDriver
from fsae_mbs.mbs import Simulation, SimulationSettings
from fsae_mbs.units import RPM

#: A heavy crank, kg m^2, so that a full-throttle free rev lasts seconds (the reaction in
#: a free rev is T_e whatever the inertia; the pitch transient has time to die out).
HEAVY_CRANK = 1.0


def with_engine_inertia(vehicle, inertia):
    powertrain = dataclasses.replace(vehicle.powertrain, engine_inertia_kg_m2=inertia)
    return dataclasses.replace(vehicle, powertrain=powertrain)


def free_rev(vehicle, throttle):
    """Standing car, clutch open in first gear, throttle ``throttle`` from 0.5 s."""
    driver = OpenLoopDriver(throttle=([0.0, 0.5, 0.55], [0.0, 0.0, throttle]), clutch=1.0, gear=1)
    settings = SimulationSettings(end_time_s=2.5, initial_gear=1, output_interval_s=0.01)
    return Simulation(vehicle, driver, settings).run()


def test_free_rev_takes_the_whole_engine_torque_and_lifts_the_nose(reference_vehicle):
    vehicle = with_engine_inertia(reference_vehicle, HEAVY_CRANK)
    idle, rev = free_rev(vehicle, 0.0), free_rev(vehicle, 1.0)
    t = rev["time_s"]
    window = (t > 1.6) & (t < 2.4)
    crank = rev["engine_speed_rpm"] * RPM
    accel = np.gradient(crank, t)[window]
    torque = rev["engine_torque_nm"][window]
    # the full map torque (not 0.8 of it) accelerates the crank
    full = [vehicle.powertrain.full_load_torque_nm(n) for n in rev["engine_speed_rpm"][window]]
    assert np.mean(torque) == pytest.approx(np.mean(full), rel=0.01)
    assert np.mean(HEAVY_CRANK * accel) == pytest.approx(np.mean(torque), rel=0.03)
    # its reaction pitches the nose up: the front axle unloads by T_e / l
    front = lambda r: (r["fz_fl_n"] + r["fz_fr_n"])[window]  # noqa: E731
    unloading = np.mean(front(idle) - front(rev))
    assert unloading == pytest.approx(np.mean(torque) / vehicle.wheelbase_m, rel=0.05)
    assert np.mean(rev["chassis_pitch_deg"][window]) < np.mean(idle["chassis_pitch_deg"][window])


def steady_left_turn(vehicle, speed_hold):
    speed = 12.0
    driver = speed_hold(speed, steering_wheel_rad=lambda t: 0.45 * min(t, 1.0), gear=2)
    settings = SimulationSettings(
        end_time_s=6.0, initial_speed_m_per_s=speed, initial_gear=2, output_interval_s=0.02
    )
    return Simulation(vehicle, driver, settings).run().window(4.0, 6.0)


def _roll_moment_of_load_transfer(vehicle, steady):
    """Sum over the axles of (F_z right - F_z left) x half track, N m (+ rolling right)."""
    moment = 0.0
    for axle, left, right in (("front", "fl", "fr"), ("rear", "rl", "rr")):
        track = vehicle.axle(axle).track_m
        moment += 0.5 * track * np.mean(steady[f"fz_{right}_n"] - steady[f"fz_{left}_n"])
    return moment


@pytest.mark.slow  # turns on the full model
def test_crank_gyroscopic_moment_rolls_a_left_turn_to_the_right(reference_vehicle, speed_hold):
    light = reference_vehicle.powertrain.engine_inertia_kg_m2  # 0.05 kg m^2
    heavy = 10.0 * light
    turns = {j: steady_left_turn(with_engine_inertia(reference_vehicle, j), speed_hold)
             for j in (light, heavy)}  # fmt: skip
    moments = {j: _roll_moment_of_load_transfer(reference_vehicle, s) for j, s in turns.items()}
    steady = turns[heavy]
    crank = np.mean(steady["engine_speed_rpm"]) * RPM
    yaw_rate = np.radians(np.mean(steady["yaw_rate_deg_per_s"]))
    expected = (heavy - light) * crank * yaw_rate  # about 150 N m
    # the same turn otherwise (lateral acceleration within 1 %) ...
    ay = {j: np.mean(s["chassis_ay_m_per_s2"]) for j, s in turns.items()}
    assert ay[heavy] == pytest.approx(ay[light], rel=0.01)
    # ... with the extra gyroscopic roll moment carried by the tyres
    assert moments[heavy] - moments[light] == pytest.approx(expected, rel=0.15)
    assert np.mean(steady["chassis_roll_deg"]) > np.mean(turns[light]["chassis_roll_deg"])
