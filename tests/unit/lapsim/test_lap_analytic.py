"""Analytic cases of the quasi-static lap model, with a stand-in tyre of constant friction.

The stand-in tyre is a Magic Formula curve whose peak is exactly ``mu Fz`` at any load
(no load sensitivity, no camber effect): then the limits have closed forms (point-mass
and rigid-axle statics), derived in each test.
"""

from __future__ import annotations

import types

import numpy as np
import pytest

from fsae_mbs.lapsim import GGVEnvelope, QuasiStaticCar, SuspensionSummary, simulate_lap
from fsae_mbs.lapsim.car import Drive
from fsae_mbs.lapsim.suspension import AxleSummary
from fsae_mbs.track import Track
from fsae_mbs.units import RPM, G
from fsae_mbs.vehicle import CORNERS, Aero, Brakes, Powertrain

MASS = 275.0
HALF_BASE = 0.775  # cg to each axle, m (50/50)
WHEELBASE = 2 * HALF_BASE
RADIUS = 0.23245  # wheel radius, m
RATIO = 10.0


class ConstantFrictionTyre:
    """Load-insensitive tyre: peak force mu Fz in both directions, ISO signs."""

    def __init__(self, mu: float):
        self.mu = mu

    def evaluate(self, fz, kappa=0.0, alpha=0.0, gamma=0.0, vx=None, pressure=None):
        d = self.mu * np.maximum(np.asarray(fz, float), 0.0)
        fx = d * np.sin(1.6 * np.arctan(12.0 * np.asarray(kappa, float)))
        fy = -d * np.sin(1.5 * np.arctan(10.0 * np.asarray(alpha, float)))
        fx, fy = np.broadcast_arrays(fx, fy)
        return types.SimpleNamespace(fx=fx, fy=fy)


def constant_power_powertrain(
    power_w: float, launch_rpm: float = 3000.0, engine_inertia: float = 0.0, torque=None
) -> Powertrain:
    """One gear, engine torque P / omega on a dense table (1/omega interpolates closely),
    or a constant ``torque``."""
    rpm = np.linspace(1000.0, 20000.0, 4000)
    torque = power_w / (rpm * RPM) if torque is None else np.full(rpm.shape, torque)
    return Powertrain(
        torque_curve_rpm=rpm,
        torque_curve_nm=torque,
        idle_speed_rpm=1000.0,
        limiter_speed_rpm=20000.0,
        launch_speed_rpm=launch_rpm,
        upshift_speed_rpm=19000.0,
        shift_time_s=0.0,
        engine_inertia_kg_m2=engine_inertia,
        engine_drag_torque_nm=0.0,
        primary_ratio=1.0,
        gear_ratios=(1.0,),
        final_drive_ratio=RATIO,
        driveline_efficiency=1.0,
        clutch_capacity_nm=1e6,
        differential="spool",
        differential_preload_nm=0.0,
        differential_bias_ratio=1.0,
    )


def make_car(
    mu=1.5,
    cg_height=0.25,
    roll_centre=0.03,
    aero=None,
    power_w=60e3,
    brake_balance=0.5,
    brake_torque=5000.0,
    drive=None,
) -> QuasiStaticCar:
    axle = AxleSummary.linear(1.15, roll_centre, 30000.0, 30000.0)
    tyre = ConstantFrictionTyre(mu)
    return QuasiStaticCar(
        name="stand-in",
        mass_kg=MASS,
        cg_height_m=cg_height,
        cg_to_front_m=HALF_BASE,
        cg_to_rear_m=HALF_BASE,
        suspension=SuspensionSummary(axle, axle),
        aero=aero or Aero(0.0, 0.0, 0.5, 1.2, 0.3),
        drive=drive or Drive(constant_power_powertrain(power_w), RADIUS),
        brakes=Brakes(brake_torque, 0.0),
        brake_balance_front=brake_balance,
        tyres={corner: tyre for corner in CORNERS},
        tyre_pressure_pa={"front": None, "rear": None},
        differential="spool",
    )


@pytest.fixture(scope="module")
def envelope():
    return GGVEnvelope.build(make_car())


# -- cornering ----------------------------------------------------------------------------
@pytest.mark.parametrize("radius", [9.125, 25.0, 60.0])
def test_circle_speed_is_sqrt_mu_g_r(envelope, radius):
    """No aero, load-insensitive tyre: each axle holds mu times its load, so v = sqrt(mu g R)."""
    result = simulate_lap(envelope, Track.circle(radius))
    expected = np.sqrt(1.5 * G * radius)
    np.testing.assert_allclose(result.speed_m_per_s, expected, rtol=2e-6)
    np.testing.assert_allclose(result.lap_time_s, 2 * np.pi * radius / expected, rtol=1e-5)
    np.testing.assert_allclose(np.abs(result.ay_m_per_s2), 1.5 * G, rtol=5e-6)


def test_cornering_limit_with_downforce():
    """Centre of pressure at the weight split, no drag: ay_max = mu (g + 1/2 rho ClA v^2 / m)."""
    aero = Aero(3.0, 0.0, 0.5, 1.2, 0.3)
    env = GGVEnvelope.build(make_car(aero=aero))
    v = env.speeds_m_per_s
    expected = 1.5 * (G + 0.5 * 1.2 * 3.0 * v**2 / MASS)
    np.testing.assert_allclose(env.ay_max_m_per_s2["left"], expected, rtol=2e-6)
    np.testing.assert_allclose(env.ay_max_m_per_s2["right"], expected, rtol=2e-6)
    # and the speed on a 40 m circle solves v^2 / R = ay_max(v) (linear interpolation of
    # ay_max between grid speeds only)
    v_circle = simulate_lap(env, Track.circle(40.0)).speed_m_per_s[0]
    exact = np.sqrt(1.5 * G / (1 / 40.0 - 1.5 * 0.5 * 1.2 * 3.0 / MASS))
    np.testing.assert_allclose(v_circle, exact, rtol=2e-3)


def test_friction_ellipse_without_load_transfer():
    """Zero cg height and roll centres, ideal brake balance (b/L): braking traces the friction
    circle mu g cos(theta); rear drive gives (a/L) mu g cos(theta) (rear tyres only)."""
    env = GGVEnvelope.build(make_car(cg_height=0.0, roll_centre=0.0, power_w=1e6))
    theta = env.theta_rad
    for side in ("left", "right"):
        brake = env.ax_brake_m_per_s2[side][5, :-1]  # the theta grid (no lean here)
        accel = env.ax_accel_m_per_s2[side][5, :-1]
        np.testing.assert_allclose(brake, 1.5 * G * np.cos(theta), rtol=1e-6, atol=1e-6)
        np.testing.assert_allclose(accel, 0.5 * 1.5 * G * np.cos(theta), rtol=1e-6, atol=1e-6)


# -- straights ----------------------------------------------------------------------------
def test_forward_pass_reproduces_traction_then_power_limited_run():
    """Rear drive from rest, no drag: traction limit with load transfer
    a_t = mu g (a/L) / (1 - mu h / L) until P/v falls below m a_t; then m v dv/ds = P/v,
    i.e. v^3 = v1^3 + 3 P (s - s1) / m. Times from dt = dv / a and m v dv = P dt."""
    mu, h, power = 0.8, 0.25, 20e3
    env = GGVEnvelope.build(make_car(mu=mu, cg_height=h, power_w=power))
    result = simulate_lap(env, Track.straight(75.0, step_m=0.5))
    a_t = mu * G * 0.5 / (1.0 - mu * h / WHEELBASE)
    v1 = power / (MASS * a_t)
    s1 = v1**2 / (2 * a_t)
    s = result.s_m
    expected = np.where(
        s <= s1, np.sqrt(2 * a_t * s), np.cbrt(v1**3 + 3 * power * np.maximum(s - s1, 0) / MASS)
    )
    np.testing.assert_allclose(result.speed_m_per_s, expected, rtol=5e-4, atol=1e-3)
    v_end = np.cbrt(v1**3 + 3 * power * (75.0 - s1) / MASS)
    t_end = v1 / a_t + MASS * (v_end**2 - v1**2) / (2 * power)
    np.testing.assert_allclose(result.lap_time_s, t_end, rtol=1e-4)
    traction = result.s_m < 0.9 * s1
    np.testing.assert_allclose(result.ax_m_per_s2[traction][1:], a_t, rtol=1e-4)


def test_rotating_inertia_adds_to_the_mass():
    """Engine-limited with constant torque T in one gear: the wheels (4 J_w) and the engine
    (eta J_e i^2, once the clutch no longer slips) spin up with the car, so
    a = (T i / r) / (m + (4 J_w + J_e i^2) / r^2) (efficiency 1); while the clutch slips
    (first gear below the launch speed) the engine inertia does not count."""
    torque, j_engine, j_wheel = 20.0, 0.05, 0.25
    pt = constant_power_powertrain(0.0, launch_rpm=3100.0, engine_inertia=j_engine, torque=torque)
    car = make_car(drive=Drive(pt, RADIUS, j_wheel))
    env = GGVEnvelope.build(car)
    force = torque * RATIO / RADIUS
    v_launch = 3100.0 * RPM * RADIUS / RATIO
    coupled = env.speeds_m_per_s > v_launch
    expected = np.where(
        coupled,
        force / (MASS + (4 * j_wheel + j_engine * RATIO**2) / RADIUS**2),
        force / (MASS + 4 * j_wheel / RADIUS**2),
    )
    np.testing.assert_allclose(env.ax_accel_m_per_s2["left"][:, 0], expected, rtol=1e-8)


def test_braking_distance_is_v2_over_2a():
    """Fixed balance beta = 0.6: the rear axle locks first, at
    d = mu g (a/L) / ((1 - beta) + mu h / L); a stop from v0 takes v0^2 / (2 d)."""
    mu, h, beta, v0 = 1.5, 0.25, 0.6, 25.0
    env = GGVEnvelope.build(make_car(mu=mu, cg_height=h, brake_balance=beta))
    decel = mu * G * 0.5 / ((1.0 - beta) + mu * h / WHEELBASE)
    distance = v0**2 / (2 * decel)
    track = Track.straight(distance, step_m=0.25)
    result = simulate_lap(env, track, start_speed_m_per_s=v0, end_speed_m_per_s=0.0)
    expected = np.sqrt(np.maximum(v0**2 - 2 * decel * result.s_m, 0.0))
    np.testing.assert_allclose(result.speed_m_per_s, expected, rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(result.lap_time_s, v0 / decel, rtol=2e-3)
    # the front axle limit is higher: mu g (b/L) / (beta - mu h / L)
    assert mu * G * 0.5 / (beta - mu * h / WHEELBASE) > decel


def test_brake_torque_limit():
    """With little brake torque the deceleration is T / (r m)."""
    env = GGVEnvelope.build(make_car(brake_torque=600.0))
    np.testing.assert_allclose(
        env.ax_brake_m_per_s2["left"][:, 0], 600.0 / (RADIUS * MASS), rtol=1e-6
    )


# -- symmetry and periodicity ------------------------------------------------------------
def s_bend_track() -> Track:
    s = np.linspace(0.0, 600.0, 13)
    kappa = np.array([0, 0.05, -0.08, 0.02, 0.1, -0.1, 0, 0.04, -0.03, 0.06, 0.0, -0.05, 0.0])
    return Track.from_curvature(s, kappa, closed=False)


def test_left_and_right_turns_give_the_same_speed(envelope):
    """The mirror image of a track swaps left and right turns; a symmetric car goes as fast,
    with the left and right wheel loads swapped."""
    track = s_bend_track()
    original = simulate_lap(envelope, track)
    mirrored = simulate_lap(envelope, track.mirrored())
    np.testing.assert_allclose(mirrored.speed_m_per_s, original.speed_m_per_s, rtol=1e-12)
    np.testing.assert_allclose(
        mirrored.channels["fz_fl_n"], original.channels["fz_fr_n"], rtol=1e-9
    )
    np.testing.assert_allclose(
        mirrored.channels["fz_rr_n"], original.channels["fz_rl_n"], rtol=1e-9
    )


def test_closed_lap_is_periodic(envelope):
    """A closed lap starts from its own periodic solution: starting the same loop at another
    point gives the same speed at every place."""
    s = np.linspace(0.0, 400.0, 9)
    kappa = np.array([0.02, 0.08, -0.03, 0.0, 0.1, 0.0, -0.06, 0.01, 0.02])
    loop = Track.from_curvature(s, kappa, closed=True)
    first = simulate_lap(envelope, loop)
    shift = 137
    order = np.roll(np.arange(loop.n_points), -shift)
    again = simulate_lap(envelope, _rotated(loop, shift))
    np.testing.assert_allclose(again.speed_m_per_s, first.speed_m_per_s[order], rtol=1e-9)
    np.testing.assert_allclose(again.lap_time_s, first.lap_time_s, rtol=1e-9)


def _rotated(track: Track, shift: int) -> Track:
    kappa = np.roll(track.curvature_1_per_m, -shift)
    s = np.append(track.s_m, track.length_m)
    return Track.from_curvature(s, np.append(kappa, kappa[0]), closed=True, step_m=None)


def test_sector_times_add_up_to_the_lap(envelope):
    result = simulate_lap(envelope, s_bend_track())
    assert sum(result.sector_times_s) == pytest.approx(result.lap_time_s, rel=1e-12)
    assert result.time_at(result.track.length_m) == pytest.approx(result.lap_time_s)
