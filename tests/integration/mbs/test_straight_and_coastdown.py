"""Straight running: a symmetric car drives straight; coast-down follows drag + rolling
resistance.

References: symmetry (a mirror-symmetric car with zero steer has no reason to turn); the
road-load equation ``M_eff dv/dt = -(0.5 rho CdA v^2 + sum QSY1 Fz R0 / R_e)`` with the
wheel loads carrying the downforce and ``M_eff`` including the wheels' and differential's
spin inertia (vehicle.toml, tyre file).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fsae_mbs.drivers.open_loop import OpenLoopDriver
from fsae_mbs.mbs import Simulation, SimulationSettings
from fsae_mbs.mbs.geometry import DRIVELINE_INERTIA_KG_M2
from fsae_mbs.tyre import Pac2002Tyre
from fsae_mbs.units import G


def test_symmetric_car_drives_straight(reference_vehicle, speed_hold):
    driver = speed_hold(15.0, steering_wheel_rad=0.0, gear=2)
    settings = SimulationSettings(
        end_time_s=7.0, initial_speed_m_per_s=15.0, initial_gear=2, output_interval_s=0.05
    )
    result = Simulation(reference_vehicle, driver, settings).run()
    assert result.final("distance_m") > 100.0
    # lateral drift below 1 cm over 100 m; heading stays put
    assert np.max(np.abs(result["chassis_y_m"])) < 0.01
    assert np.max(np.abs(result["chassis_yaw_deg"])) < 0.01
    assert result.final("speed_m_per_s") == pytest.approx(15.0, abs=0.1)
    np.testing.assert_allclose(result["fz_fl_n"], result["fz_fr_n"], rtol=1e-6)


def test_coast_down_follows_road_load(reference_vehicle):
    v0, duration = 20.0, 6.0
    driver = OpenLoopDriver(throttle=0.0, clutch=1.0, gear=0)
    settings = SimulationSettings(
        end_time_s=duration, initial_speed_m_per_s=v0, initial_gear=0, output_interval_s=0.05
    )
    result = Simulation(reference_vehicle, driver, settings).run()

    car = reference_vehicle
    tyre = Pac2002Tyre.from_tir(car.tyre_file)
    c = tyre.coefficients
    assert c["QSY2"] == c["QSY3"] == c["QSY4"] == 0.0  # the prediction below assumes it
    aero, mass = car.aero, car.mass
    corner = mass.total_mass_kg * G / 4.0
    radius = float(tyre.effective_rolling_radius(corner, omega=v0 / 0.23))
    spin = 4.0 * mass.wheel_spin_inertia_kg_m2 + DRIVELINE_INERTIA_KG_M2
    m_eff = mass.total_mass_kg + spin / radius**2

    def road_load(t, v):
        loads = mass.total_mass_kg * G + aero.downforce_n(v[0])
        rolling = c["QSY1"] * loads * tyre.unloaded_radius / radius
        return [-(aero.drag_n(v[0]) + rolling) / m_eff]

    times = result["time_s"]
    predicted = solve_ivp(road_load, (0.0, duration), [v0], t_eval=times, rtol=1e-10).y[0]
    speed = result["speed_m_per_s"]
    # the speed lost follows the prediction within 5 % all the way down
    late = times > 1.0
    loss, expected = v0 - speed[late], v0 - predicted[late]
    np.testing.assert_allclose(loss, expected, rtol=0.05)
    assert result.final("engine_speed_rpm") == pytest.approx(
        car.powertrain.idle_speed_rpm, rel=0.02
    )


def test_walking_pace_coast_does_not_ring(reference_vehicle):
    """At 4 km/h the tyre carcass spring against the wheel's spin inertia is a lightly
    damped mode of about 30 Hz; carried explicitly from step to step it grew into a limit
    cycle of Fx = +-1200 N on every wheel (the Ackermann event's 4 km/h circle, before the
    spin took the tyre's slope implicitly). Coasting, each tyre carries its rolling
    resistance only, QSY1 Fz R0 / R_e: about 7 N."""
    driver = OpenLoopDriver(throttle=0.0, clutch=1.0, gear=0)
    settings = SimulationSettings(end_time_s=3.0, initial_speed_m_per_s=1.1, initial_gear=0)
    result = Simulation(reference_vehicle, driver, settings).run()
    late = result["time_s"] > 0.5
    for code in ("fl", "fr", "rl", "rr"):
        fx = result[f"fx_{code}_n"][late]
        assert np.max(np.abs(fx)) < 15.0, code
        assert np.ptp(result[f"slip_ratio_{code}"][late]) < 0.01, code
    assert result.final("speed_m_per_s") > 0.5  # still rolling
