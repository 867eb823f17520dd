"""Limit-speed search and the events' post-processing, checked on known answers."""

import math

import numpy as np
import pytest

from fsae_mbs.events import Skidpad
from fsae_mbs.events.analysis import (
    SteadyPoint,
    crossing_times,
    lock_times,
    photocell_time_s,
    skidpad_circle_time_s,
    tilt_summary,
    understeer_gradient,
)
from fsae_mbs.events.search import SearchRun, limit_speed_search
from fsae_mbs.units import G


def test_search_brackets_then_bisects_to_the_tolerance():
    limit = 11.37
    calls = []

    def run_at(speed):
        calls.append(speed)
        return SearchRun(speed, speed <= limit, "")

    outcome = limit_speed_search(run_at, start_m_per_s=8.0, step_m_per_s=1.0,
                                 tolerance_m_per_s=0.05, max_runs=20)  # fmt: skip
    assert outcome.limit_speed_m_per_s <= limit < outcome.lowest_unstable_m_per_s
    assert outcome.lowest_unstable_m_per_s - outcome.limit_speed_m_per_s <= 0.05
    assert calls[:5] == [8.0, 9.0, 10.0, 11.0, 12.0]
    assert outcome.best.speed_m_per_s == outcome.limit_speed_m_per_s


def test_search_reports_when_no_speed_is_stable():
    outcome = limit_speed_search(lambda v: SearchRun(v, False, "spin"), 5.0, 2.0, 0.1, 10)
    assert outcome.limit_speed_m_per_s is None and "no stable speed" in outcome.reason
    assert outcome.best is None


def test_circle_time_between_crossings_of_the_timing_line():
    # a point on the skidpad line at constant speed: the circle takes 2 pi R / v
    skidpad, speed = Skidpad(straight_m=10.0), 11.0
    path = skidpad.path()
    time = np.arange(0.0, path.length_m / speed, 0.01)
    x = np.array([path.point_at(speed * t)[0] for t in time])
    circle, start = skidpad_circle_time_s(time, x, skidpad.timing_line_x_m)
    assert circle == pytest.approx(2 * math.pi * skidpad.radius_m / speed, rel=1e-4)
    assert start == pytest.approx(10.0 / speed, abs=1e-3)
    assert skidpad_circle_time_s(time[:300], x[:300], 10.0) == (None, None)


def test_photocell_and_lock_times():
    time = np.linspace(0.0, 5.0, 501)
    distance = 0.5 * 8.0 * time**2  # constant 8 m/s^2
    expected = math.sqrt(2 * 75.0 / 8.0) - math.sqrt(2 * 0.3 / 8.0)
    assert photocell_time_s(time, distance, 0.3, 75.0) == pytest.approx(expected, abs=1e-3)
    speed = np.maximum(20.0 - 8.0 * time, 0.0)
    spin = {"fl": np.where(time < 1.0, speed / 0.23, 0.0), "rr": speed / 0.23}
    locks = lock_times(time, speed, spin, start_time_s=0.0)
    assert locks["fl"] == pytest.approx(1.0, abs=0.011) and locks["rr"] is None
    assert crossing_times(time, distance, 4.0).size == 1


def test_moving_average_keeps_a_ramp_and_flattens_a_spike():
    from fsae_mbs.events.analysis import moving_average

    time = np.arange(0.0, 2.0, 0.01)
    assert moving_average(time, 3.0 * time, 0.1)[50:150] == pytest.approx(3.0 * time[50:150])
    spike = np.where(np.arange(time.size) == 100, 10.0, 0.0)
    assert moving_average(time, spike, 0.1).max() == pytest.approx(10.0 / 11.0)  # 11 samples


def test_tilt_summary_finds_the_lowest_uphill_load():
    angle = np.linspace(0.0, 60.0, 61)
    theta = np.radians(angle)
    # rigid car, half track 0.56 m, CoG height 0.25 m: uphill load ~ cos - (h / t) sin
    uphill = 337.0 * (np.cos(theta) - 0.25 / 0.56 * np.sin(theta))
    summary = tilt_summary(angle, {"fl": uphill, "fr": 700.0 * np.cos(theta)})
    assert summary["lowest_wheel"] == "fl" and summary["angle_deg_at_min"] == 60.0
    assert summary["passed"] == (uphill.min() > 0.0)


def test_understeer_gradient_recovers_a_known_k_us():
    wheelbase, speed, k_us = 1.55, 50 / 3.6, 0.02  # rad per g
    points = []
    for ay_g in (0.2, 0.4, 0.6, 0.8, 1.0, 1.2):
        steer = wheelbase * G / speed**2 * ay_g + k_us * ay_g
        steer *= 1.0 if ay_g < 1.1 else 1.5  # beyond the linear range
        points.append(SteadyPoint(steer / 0.2, steer, ay_g * G, -0.01 * ay_g, speed, 0.0))
    result = understeer_gradient(points, wheelbase)
    assert result["k_us_rad_per_g"] == pytest.approx(k_us, rel=1e-9)
    assert result["linear_points"] == 5 and result["linear_limit_g"] == pytest.approx(1.0)
    assert result["beta_gradient_deg_per_g"] == pytest.approx(math.degrees(-0.01))
    expected = result["slope_rad_per_g"] - wheelbase * G / result["speed_m_per_s"] ** 2
    assert result["k_us_rad_per_g"] == pytest.approx(expected)


@pytest.mark.slow  # ten skidpad runs on the plant
def test_skidpad_search_on_the_plant_finds_the_friction_limit():
    from plant import Plant, PlantParameters, simulate  # the tests' bicycle plant

    from fsae_mbs.drivers import MiniEventDriver, PathFollower

    skidpad = Skidpad(straight_m=20.0, end_distance_m=20.0 + 2 * 57.3 + 5.0)
    vehicle = _plant_vehicle()
    limit = math.sqrt(PlantParameters().friction * G * skidpad.radius_m)

    def run_at(speed):
        event = skidpad.event(vehicle, speed)
        follower = PathFollower(event.path, 1.55, 0.2)
        driver = MiniEventDriver(event, path_follower=follower)
        simulate(Plant.at_speed(speed, gear=event.initial_gear), driver, 60.0)
        return SearchRun(speed, driver.outcome.completed, driver.outcome.reason)

    outcome = limit_speed_search(run_at, 0.8 * limit, 1.0, 0.1, max_runs=10)
    assert 0.9 * limit < outcome.limit_speed_m_per_s < limit  # the point-mass bound


def _plant_vehicle():
    """The few vehicle fields the skidpad definition reads (gear choice, the steering lock
    of its abort), from the plant and the driver's default lock."""
    from types import SimpleNamespace

    from plant import PlantParameters

    overall = PlantParameters().overall_ratios
    powertrain = SimpleNamespace(
        gear_ratios=overall, upshift_speed_rpm=11000.0,  # only the number of gears is read
        overall_ratio=lambda gear: overall[gear - 1],
    )  # fmt: skip
    steering = SimpleNamespace(steering_wheel_limit_rad=math.radians(120.0))
    return SimpleNamespace(powertrain=powertrain, steering=steering)
