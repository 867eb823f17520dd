"""Moving and uneven roads: a tilting platform (quick FSAE tilt test) and a kerb strike.

References: statics of the car on a plane at angle phi (sum of normal loads W cos(phi),
of in-plane lateral forces W sin(phi)); rigid-body statics of the uphill share,
``0.5 - (h/t) tan(phi)``, which a compliant car (its mass moves downhill) falls below;
exudyn_notes "Lessons" (a code that measured deflection vertically let the hubs float).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from fsae_mbs.drivers.open_loop import OpenLoopDriver
from fsae_mbs.mbs import Kerb, Simulation, SimulationSettings, TiltingPlatform
from fsae_mbs.units import G

CODES = ("fl", "fr", "rl", "rr")


def test_tilt_platform_quasi_static_loads(reference_vehicle):
    angle = math.radians(30.0)
    road = TiltingPlatform(rate_rad_per_s=math.radians(10.0), max_angle_rad=angle)
    driver = OpenLoopDriver(brake=1.0, clutch=1.0, gear=0)  # parked, brakes on
    settings = SimulationSettings(end_time_s=5.0, road=road, initial_gear=0)
    result = Simulation(reference_vehicle, driver, settings).run()
    held = result.window(4.0, 5.0)
    weight = reference_vehicle.mass.total_mass_kg * G
    fz = {c: np.mean(held[f"fz_{c}_n"]) for c in CODES}
    fy = sum(np.mean(held[f"fy_{c}_n"]) for c in CODES)
    assert sum(fz.values()) == pytest.approx(weight * math.cos(angle), rel=0.01)
    assert fy == pytest.approx(weight * math.sin(angle), rel=0.01)
    uphill = (fz["fl"] + fz["rl"]) / sum(fz.values())
    h = reference_vehicle.mass.centre_of_mass_m[2]
    track = 0.5 * (reference_vehicle.front.track_m + reference_vehicle.rear.track_m)
    rigid = 0.5 - h / track * math.tan(angle)
    assert 0.9 * rigid < uphill < rigid
    # the tyres stay on the platform: deflections are those of their normal loads
    for code in CODES:
        assert np.mean(held[f"tyre_deflection_{code}_mm"]) > 3.0
    assert np.max(np.abs(held["spin_fl_rad_per_s"])) < 0.05  # the brakes hold


def test_kerb_strike_loads_the_left_wheels_only(reference_vehicle):
    kerb = Kerb(x_start_m=3.0, length_m=0.6, height_m=0.05, y_min_m=0.3)
    settings = SimulationSettings(
        end_time_s=1.2, initial_speed_m_per_s=10.0, road=kerb, output_interval_s=0.002
    )
    result = Simulation(reference_vehicle, OpenLoopDriver(throttle=0.2), settings).run()
    static = 0.5 * reference_vehicle.mass.total_mass_kg * G / 2
    assert np.max(result["fz_fl_n"]) > 1.5 * static  # the left front rides over it
    assert np.max(result["wheel_travel_fl_mm"]) > 20.0
    assert np.max(np.abs(result["fz_fr_n"] - result["fz_fr_n"][0])) < np.max(
        result["fz_fl_n"] - result["fz_fl_n"][0]
    )
    assert np.all(np.isfinite(result["fz_rl_n"]))
