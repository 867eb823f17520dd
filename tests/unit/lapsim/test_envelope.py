"""The g-g-v envelope of the reference car checked against direct PAC2002 evaluations.

The envelope interpolates tables of tyre peaks; here the peaks are found again by dense
slip sweeps of ``Pac2002Tyre.evaluate`` at the loads and inclinations the car model gives,
and the limits must sit exactly where an axle (or tyre) saturates.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fsae_mbs import load_vehicle
from fsae_mbs.lapsim import GGVEnvelope, QuasiStaticCar
from fsae_mbs.tyre import Pac2002Tyre
from fsae_mbs.units import G

REPO = Path(__file__).resolve().parents[3]
ALPHA = np.linspace(-0.5, 0.5, 20001)
KAPPA = np.linspace(-0.5, 0.5, 20001)


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(REPO / "vehicles" / "fsae_reference")


@pytest.fixture(scope="module")
def tyre(vehicle):
    return Pac2002Tyre.from_tir(vehicle.tyre_file).with_road_friction(0.75)


@pytest.fixture(scope="module")
def envelope(vehicle):
    return GGVEnvelope.build(QuasiStaticCar.from_vehicle(vehicle, road_friction=0.75))


def peak_fy(tyre, fz, gamma, pressure, positive=True):
    fy = tyre.evaluate(fz=fz, alpha=ALPHA, gamma=gamma, pressure=pressure).fy
    return fy.max() if positive else -fy.min()


def test_cornering_limit_saturates_an_axle(envelope, tyre):
    """At the steady limit (ax = 0) one axle's lateral force equals what its two tyres can give:
    their lateral peaks, at the rear reduced on the friction ellipse by the drive force
    that holds the speed (drag and rolling resistance). The limited-slip differential
    splits that drive in proportion to the rear tyres' traction peaks, by at most its bias
    ratio, and the split's yaw moment ``t_r / 2 (F_right - F_left)`` moves lateral force
    from the front to the rear: ``F_front = (m ay b - M) / L``. Peaks from direct sweeps at
    the model's loads and inclinations; to 0.5 % (the table is least exact for the light
    inner tyre, where the tyre's friction kinks at FZMIN)."""
    car = envelope.car
    bias = car.differential_bias_ratio
    for v in (5.0, 20.0):
        ay = float(envelope.ay_max(v, steady=True))
        state = car.corner_states(v, 0.0, ay)
        fz, gamma = state["fz_n"], state["inclination_rad"]
        pressure = car.tyre_pressure_pa["front"]
        lateral = [peak_fy(tyre, fz[i], gamma[i], pressure) for i in range(4)]
        fx_peak = {
            i: tyre.evaluate(fz=fz[i], kappa=KAPPA, gamma=gamma[i], pressure=pressure).fx.max()
            for i in (2, 3)
        }
        drive = float(car.resistance_n(v))
        ratio = min(max(fx_peak[3] / fx_peak[2], 1.0 / bias), bias)  # right / left
        left, right = drive / (1.0 + ratio), drive * ratio / (1.0 + ratio)
        moment = 0.5 * car.suspension.rear.track_m * (right - left)
        for i, force in ((2, left), (3, right)):
            lateral[i] *= np.sqrt(1.0 - (force / fx_peak[i]) ** 2)
        need_front = car.mass_kg * ay * car.front_weight_fraction - moment / car.wheelbase_m
        need_rear = car.mass_kg * ay - need_front
        use = [need_front / (lateral[0] + lateral[1]), need_rear / (lateral[2] + lateral[3])]
        assert max(use) == pytest.approx(1.0, abs=5e-3)


def test_g_g_diagram_leans_towards_braking(envelope):
    """With the drag off the driven tyres and load moved onto the front, the car corners
    harder than it can at constant speed: ay_max is above the steady limit (measured
    0.24 % at 5 m/s to 1.6 % at 25 m/s), and there the forward limit is a deceleration
    of at least the coasting one; at the steady limit the car holds its speed."""
    for v in (5.0, 15.0, 25.0):
        steady, largest = float(envelope.ay_max(v, steady=True)), float(envelope.ay_max(v))
        assert largest > 1.001 * steady
        coast = np.interp(v, envelope.speeds_m_per_s, envelope.coast_decel_m_per_s2)
        accel, brake = (float(x) for x in envelope.ax_limits(v, largest))
        assert accel <= -coast + 1e-6 and brake >= -accel
        assert float(envelope.ax_limits(v, steady)[0]) == pytest.approx(0.0, abs=1e-6)


def test_straight_braking_limit_locks_the_first_axle(envelope, tyre):
    """Full braking on a straight with 62 % front: at the limit the first axle to lock has
    its braking force equal to its tyres' peak (direct kappa sweeps, 0.2 %)."""
    car = envelope.car
    v = 15.0
    decel = float(envelope.ax_limits(v, 0.0)[1])
    state = car.corner_states(v, -decel, 0.0)
    brake_force = car.mass_kg * decel - float(car.resistance_n(v))
    beta = car.brake_balance_front
    ratios = []
    for index, share in ((0, beta), (2, 1.0 - beta)):
        load, gamma = state["fz_n"][index], state["inclination_rad"][index]
        pressure = car.tyre_pressure_pa["front"]
        fx = tyre.evaluate(fz=load, kappa=KAPPA, gamma=gamma, pressure=pressure).fx
        ratios.append(0.5 * share * brake_force / -fx.min())
    assert max(ratios) == pytest.approx(1.0, abs=2e-3)


def test_envelope_shape(envelope):
    """Downforce raises the cornering limit with speed; braking falls with lateral use;
    left and right agree for the symmetric tyre file (its offsets allow 0.5 %)."""
    left, right = envelope.ay_max_m_per_s2["left"], envelope.ay_max_m_per_s2["right"]
    assert np.all(np.diff(left) > 0.0)
    np.testing.assert_allclose(left, right, rtol=5e-3)
    brake = envelope.ax_brake_m_per_s2["left"]
    assert np.all(np.diff(brake, axis=1) <= 1e-9)
    assert np.all(brake[:, -1] >= envelope.coast_decel_m_per_s2 - 1e-9)
    assert 1.0 * G < left[0] < 2.5 * G


def test_cornering_speed_solves_the_circle(envelope):
    """cornering_speed returns v with v^2 |kappa| = ay_max(v) (exact for the interpolation)."""
    kappa = np.array([0.2, 0.05, -0.02, -0.1])
    v = envelope.cornering_speed(kappa)
    limit = np.where(kappa > 0, envelope.ay_max(v, True), envelope.ay_max(v, False))
    np.testing.assert_allclose(v**2 * np.abs(kappa), limit, rtol=1e-9)
    # a gentle bend (or a straight) does not limit the speed below the top of the grid
    gentle = np.array([0.0, 0.005])
    np.testing.assert_allclose(envelope.cornering_speed(gentle), envelope.top_speed_m_per_s)


def test_boundary_is_a_closed_g_g_curve(envelope):
    ay, ax = envelope.boundary(15.0)
    assert ay.shape == ax.shape
    assert ax.min() == pytest.approx(-float(envelope.ax_limits(15.0, 0.0)[1]))
    assert ax.max() == pytest.approx(float(envelope.ax_limits(15.0, 0.0)[0]))
    assert np.abs(ay).max() == pytest.approx(float(envelope.ay_max(15.0)), rel=1e-3)


def test_boundary_search_brackets_the_boundary():
    """The envelope's search (ITP) on analytic margins: a smooth one (boundary 1), a kinked
    one (min of two lines, boundary 0.3) and a flat-then-falling one (boundary 2.5) are found
    to the tolerance from the feasible side; an element infeasible at its low end returns
    it, one feasible at its high end returns that."""
    from fsae_mbs.lapsim.envelope import TOLERANCE, _largest_feasible

    boundary = np.array([1.0, 0.3, 2.5, 0.0, 4.0])

    def margin(x, index):
        smooth = 1.0 - x**2
        kinked = np.minimum(0.3 - x, 10.0 * (0.3 - x))
        flat = np.minimum(1.0, 2.5 - x)
        low_infeasible = -1.0 - x
        high_feasible = 5.0 - x
        table = np.array([smooth, kinked, flat, low_infeasible, high_feasible])
        return table[index, np.arange(index.size)]

    found = _largest_feasible(np.zeros(5), np.full(5, 4.0), margin)
    assert np.all(found <= boundary) and np.all(found >= boundary - TOLERANCE)


def test_rear_drive_split_follows_the_differential(envelope):
    """The drive shares in proportion to the rear tyres' traction peaks within what the
    differential can do (an open one: equally; a limited-slip one: at most its bias ratio,
    the definition of that ratio; a spool: wholly), and the split's yaw moment is
    ``t_r / 2 (F_right - F_left)``."""
    import dataclasses

    from fsae_mbs.lapsim.envelope import rear_drive_split

    car = envelope.car
    half_track = 0.5 * car.suspension.rear.track_m
    bias = car.differential_bias_ratio
    cases = {"open": 1.0, "limited_slip": bias, "spool": 3.0}  # right / left, peaks 1500 / 500 N
    for law, ratio in cases.items():
        left, right, moment = rear_drive_split(
            dataclasses.replace(car, differential=law), 1000.0, 500.0, 1500.0
        )
        assert left + right == pytest.approx(1000.0, rel=1e-12)
        assert right / left == pytest.approx(ratio, rel=1e-12)
        assert moment == pytest.approx(half_track * (right - left), rel=1e-12)


def test_lap_channels_hold_the_yaw_balance(vehicle):
    """At every point of a lap the channels' tyre forces give m ay and no yaw moment about
    the centre of mass (steady state): ``a Fy_front - b Fy_rear + t_r / 2 (Fx_rr - Fx_rl)
    = 0``, with the drive split of the differential; to 1e-6 N m."""
    from fsae_mbs.lapsim.channels import lap_channels
    from fsae_mbs.lapsim.lap import simulate_lap
    from fsae_mbs.track import load_track

    result = simulate_lap(vehicle, load_track(REPO / "tracks" / "fsae_autocross.csv"))
    channels = lap_channels(result)
    car = result.envelope.car
    fy = {code: channels[f"fy_{code}_n"] for code in ("fl", "fr", "rl", "rr")}
    fx = {code: channels[f"fx_{code}_n"] for code in ("rl", "rr")}
    front, rear = fy["fl"] + fy["fr"], fy["rl"] + fy["rr"]
    np.testing.assert_allclose(front + rear, car.mass_kg * result.ay_m_per_s2, atol=1e-6)
    moment = car.cg_to_front_m * front - car.cg_to_rear_m * rear
    moment += 0.5 * car.suspension.rear.track_m * (fx["rr"] - fx["rl"])
    np.testing.assert_allclose(moment, 0.0, atol=1e-6)
    assert np.abs(fx["rr"] - fx["rl"]).max() > 100.0  # the split does yaw the car here
