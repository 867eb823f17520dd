"""The lap model of the reference car: PAC2002 tyre, kinematics, load transfer, set-up effects."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from support import reference_data

from fsae_mbs import load_vehicle
from fsae_mbs.kinematics import axle_metrics
from fsae_mbs.lapsim import GGVEnvelope, QuasiStaticCar, simulate_lap
from fsae_mbs.lapsim.lap import _Passes
from fsae_mbs.lapsim.suspension import SuspensionSummary
from fsae_mbs.track import Track, load_track
from fsae_mbs.tyre import Pac2002Tyre
from fsae_mbs.units import RPM, G

REPO = Path(__file__).resolve().parents[3]
FSG = reference_data("tracks", "amz_fssim_FSG_centreline.csv")
AUTOCROSS = REPO / "tracks" / "fsae_autocross.csv"


@pytest.fixture(scope="module")
def vehicle():
    """The reference car on the tyre's test surface (road 1.0), as these checks were made;
    the FSAE road (0.75) is the subject of test_road_friction_slows_the_lap."""
    return load_vehicle(REPO / "vehicles" / "fsae_reference").on_road(1.0)


@pytest.fixture(scope="module")
def tyre(vehicle):
    return Pac2002Tyre.from_tir(vehicle.tyre_file)


@pytest.fixture(scope="module")
def car(vehicle, tyre):
    return QuasiStaticCar.from_vehicle(vehicle, tyre=tyre)


@pytest.fixture(scope="module")
def envelope(car):
    return GGVEnvelope.build(car)


@pytest.fixture(scope="module")
def autocross_lap(envelope):
    return simulate_lap(envelope, load_track(AUTOCROSS))


def envelope_with(vehicle, tyre, values, road_friction=1.0):
    setup = vehicle.setup.with_values(values)
    car = QuasiStaticCar.from_vehicle(vehicle.with_setup(setup), road_friction, tyre=tyre)
    return GGVEnvelope.build(car)


# -- the car -------------------------------------------------------------------------------
def test_car_data_come_from_the_vehicle(vehicle, car):
    """Reference car: 275 kg, 50/50 at 250 mm height, wheelbase 1.55 m, tracks 1.15/1.10 m."""
    assert car.mass_kg == 275.0
    assert car.cg_height_m == pytest.approx(0.2499646)
    assert car.cg_to_front_m == pytest.approx(0.775) and car.cg_to_rear_m == pytest.approx(0.775)
    assert car.suspension.front.track_m == pytest.approx(1.15)
    assert car.suspension.rear.track_m == pytest.approx(1.10)
    assert car.brake_balance_front == vehicle.setup.brake_balance_front


def test_suspension_summary_agrees_with_the_kinematics(vehicle):
    """Roll centres and roll stiffness are the kinematics' own design metrics."""
    summary = SuspensionSummary.from_vehicle(vehicle)
    for axle in ("front", "rear"):
        metrics = axle_metrics(vehicle, axle)
        mine = summary.axle(axle)
        assert mine.roll_centre_height_m * 1e3 == pytest.approx(metrics["roll_centre_height_mm"],
                                                                abs=1e-6)  # fmt: skip
        assert np.radians(1.0) * mine.roll_stiffness_nm_per_rad == pytest.approx(
            metrics["roll_stiffness_nm_per_deg"], rel=1e-9
        )
        assert mine.wheel_rate_n_per_m == pytest.approx(metrics["wheel_rate_n_per_m"], rel=1e-9)
        assert mine.static_camber_rad == pytest.approx(vehicle.setup.axle(axle).static_camber_rad,
                                                       abs=1e-9)  # fmt: skip
        # small-roll camber of the outer (right) wheel in a left turn
        roll = np.radians(0.1)
        change = mine.cambers_rad(0.0, roll)[1] - mine.static_camber_rad
        assert np.degrees(change) / 0.1 == pytest.approx(
            metrics["roll_camber_deg_per_deg"], rel=0.02
        )


def test_static_loads_and_equilibrium(car):
    """At rest the four loads carry the weight, 50/50 (reference car); in any quasi-steady state the
    loads carry weight plus downforce and the left-right differences balance the roll
    moment m ay h (geometric plus elastic transfer add up to it)."""
    state = car.corner_states(0.0, 0.0, 0.0)
    np.testing.assert_allclose(state["fz_n"], car.weight_n / 4, rtol=1e-12)
    v, ax, ay = np.array([15.0, 25.0]), np.array([3.0, -8.0]), np.array([12.0, -15.0])
    state = car.corner_states(v, ax, ay)
    fz = state["fz_n"]
    np.testing.assert_allclose(fz.sum(axis=0), car.weight_n + car.aero.downforce_n(v), rtol=1e-12)
    tracks = [car.suspension.front.track_m, car.suspension.rear.track_m]
    roll_moment = (fz[1] - fz[0]) * tracks[0] / 2 + (fz[3] - fz[2]) * tracks[1] / 2
    np.testing.assert_allclose(roll_moment, car.mass_kg * ay * car.cg_height_m, rtol=1e-9)
    pitch = (fz[2] + fz[3] - (fz[0] + fz[1])) * car.wheelbase_m / 2
    aero = car.aero
    expected = (
        car.mass_kg * ax * car.cg_height_m + aero.drag_n(v) * aero.centre_of_pressure_height_m
    )
    expected += (1 - 2 * aero.centre_of_pressure_front) * aero.downforce_n(v) * car.wheelbase_m / 2
    np.testing.assert_allclose(pitch, expected, rtol=1e-9)
    assert np.all(state["roll_rad"] * ay > 0)  # rolls towards the outside


def test_launch_and_gearing(car):
    """Drive force at rest: torque at the launch speed through first gear
    (1.6 x 2.5 x 3.5 = 14.0, efficiency 0.8, radius 232.45 mm); top gear reached at the
    limiter speed."""
    pt = car.drive.powertrain
    force = car.drive.force_n(0.0)
    expected = pt.full_load_torque_nm(pt.launch_speed_rpm) * 14.0 * 0.8 / 0.23245
    assert force == pytest.approx(expected, rel=1e-9)
    v = 20.0  # 1.6 x 1.8 x 3.5 = 10.08: 8283 rpm in second gear
    assert car.drive.gear(v) == 2
    assert car.drive.engine_speed_rpm(v) == pytest.approx(v / 0.23245 * 10.08 / RPM)
    assert car.drive.force_n(car.drive.top_gear_limiter_speed_m_per_s * 1.01) == 0.0


# -- laps ----------------------------------------------------------------------------------
def test_fsg_centreline_laps(envelope):
    """The AMZ FSG centreline: a periodic lap inside the envelope at every point."""
    result = simulate_lap(envelope, load_track(FSG))
    check_inside_envelope(result)
    assert result.speed_m_per_s.min() > 5.0
    assert result.lap_time_s == pytest.approx(np.sum(result.track.segment_lengths_m / (
        0.5 * (result.speed_m_per_s + np.roll(result.speed_m_per_s, -1)))), rel=1e-12)  # fmt: skip


def check_inside_envelope(result):
    """No point beyond the cornering limit or the g-g-v envelope.

    The passes integrate each step with the mean of the limits at its two ends (at the
    speeds reached, also where the speed is capped at a rising cornering limit), so a
    step's constant acceleration stays within the larger of the two points' limits.
    """
    speed, ay = result.speed_m_per_s, result.ay_m_per_s2
    assert np.all(speed <= result.channels["cornering_limit_m_per_s"] * (1 + 1e-9))
    left = ay >= 0
    limit = np.where(
        left, result.envelope.ay_max(speed, True), result.envelope.ay_max(speed, False)
    )
    assert np.all(np.abs(ay) <= limit * (1 + 1e-6))
    accel, brake = result.envelope.ax_limits(speed, ay)
    ds = result.track.segment_lengths_m
    following = np.roll(speed, -1)[: ds.size]
    step = (following**2 - speed[: ds.size] ** 2) / (2 * ds)
    accel_next, brake_next = np.roll(accel, -1)[: ds.size], np.roll(brake, -1)[: ds.size]
    # 1e-6 m/s^2: the interpolation of the limits between the pass and ax_limits
    assert np.all(step <= np.maximum(accel[: ds.size], accel_next) + 1e-6)
    assert np.all(-step <= np.maximum(brake[: ds.size], brake_next) + 1e-6)


@pytest.mark.parametrize("path", [AUTOCROSS, FSG], ids=["autocross", "fsg"])
def test_laps_stay_inside_the_envelope_on_the_fsae_road(vehicle, tyre, path):
    """On the FSAE road (0.75) the autocross follows rising cornering limits at a_y max,
    where the traction left is near zero: the steps there must not accelerate beyond it
    (they did by up to 6 mm/s^2 when the end of a capped step kept the predictor's limit)."""
    road = GGVEnvelope.build(QuasiStaticCar.from_vehicle(vehicle, 0.75, tyre=tyre))
    check_inside_envelope(simulate_lap(road, load_track(path)))


def test_autocross_lap_channels(autocross_lap):
    result = autocross_lap
    check_inside_envelope(result)
    channels = result.channels
    total = sum(channels[f"fz_{c}_n"] for c in ("fl", "fr", "rl", "rr"))
    weight = result.envelope.car.weight_n + result.envelope.car.aero.downforce_n(
        result.speed_m_per_s
    )
    np.testing.assert_allclose(total, weight, rtol=1e-9)
    # tyre forces carry m ay: lateral forces of the four tyres sum to it
    fy = sum(channels[f"fy_{c}_n"] for c in ("fl", "fr", "rl", "rr"))
    np.testing.assert_allclose(fy, result.envelope.car.mass_kg * result.ay_m_per_s2, rtol=1e-9,
                               atol=1e-6)  # fmt: skip
    # slip angles: the tyre's ISO sign gives Fy < 0 for alpha > 0 (pac2002 module doc)
    strong = np.abs(channels["fy_fr_n"]) > 500
    assert np.all(
        np.sign(channels["slip_angle_fr_deg"][strong]) == -np.sign(channels["fy_fr_n"][strong])
    )
    assert np.all(np.abs(channels["slip_angle_fr_deg"]) < 23.0)
    assert set(np.unique(channels["gear"])) <= {1, 2, 3}
    assert np.all(channels["engine_speed_rpm"] <= 11500.0 + 1e-6)
    assert result.time_at(result.track.length_m) == pytest.approx(result.lap_time_s)


def test_left_and_right_turns_mirror_with_the_real_tyre(envelope, autocross_lap):
    """The mirrored autocross (left and right turns swapped) with the symmetric tyre file:
    the same lap time (tyre offsets allow 0.1 %), left and right loads swapped."""
    mirrored = simulate_lap(envelope, load_track(AUTOCROSS).mirrored())
    assert mirrored.lap_time_s == pytest.approx(autocross_lap.lap_time_s, rel=1e-3)
    np.testing.assert_allclose(mirrored.channels["fz_fl_n"], autocross_lap.channels["fz_fr_n"],
                               rtol=0.02, atol=20.0)  # fmt: skip
    np.testing.assert_allclose(mirrored.channels["camber_rr_deg"],
                               autocross_lap.channels["camber_rl_deg"], atol=0.05)  # fmt: skip


def test_road_friction_slows_the_lap(vehicle, tyre, envelope, autocross_lap):
    """The FSAE road (0.75 of the test surface, through LMUX/LMUY): lower limits, slower."""
    wet = GGVEnvelope.build(QuasiStaticCar.from_vehicle(vehicle, 0.75, tyre=tyre))
    assert np.all(wet.ay_max_m_per_s2["left"] < envelope.ay_max_m_per_s2["left"])
    assert simulate_lap(wet, load_track(AUTOCROSS)).lap_time_s > autocross_lap.lap_time_s


def test_circle_speed_matches_the_tyre_limit(envelope):
    """On a 9.125 m skidpad circle the speed is the one the car can hold: v^2 / R is the
    steady cornering limit, not the larger one it reaches only braking (the lap slows from
    the latter to the former)."""
    result = simulate_lap(envelope, Track.circle(9.125, left=False))
    v = result.speed_m_per_s
    steady = envelope.ay_max(v, left=False, steady=True)
    np.testing.assert_allclose(v**2 / 9.125, steady, rtol=1e-6)
    assert np.all(steady < envelope.ay_max(v, left=False))
    assert 1.2 * G < v[0] ** 2 / 9.125 < 3.0 * G  # a slick's grip, not more (mu ~2.2-2.5)


def test_closed_lap_restarts_where_it_arrives(envelope):
    """Beyond the steady cornering limit the car must brake, so a closed lap started at its
    slowest corner's limit arrives back there slower: it starts again from that speed
    (periodic to 1e-9 m/s), and the repeated pass, which takes the first pass's speeds
    from where both are at the cornering limit, equals the whole pass."""
    track = load_track(AUTOCROSS)
    result = simulate_lap(envelope, track)
    first = int(np.argmin(result.channels["cornering_limit_m_per_s"]))
    assert result.speed_m_per_s[first] < result.channels["cornering_limit_m_per_s"][first]
    order = np.append(np.roll(np.arange(track.n_points), -first), first)
    limit = envelope.cornering_speed(track.curvature_1_per_m)[order]
    passes = _Passes(
        envelope, track.curvature_1_per_m[order], limit, np.roll(track.segment_lengths_m, -first)
    )
    start = passes.forward(float(limit[0]))
    whole = passes.forward(float(start[-1]))
    np.testing.assert_array_equal(passes.forward(float(start[-1]), rejoin=start), whole)
    assert whole[-1] == pytest.approx(start[-1], abs=1e-9)


# -- set-up effects --------------------------------------------------------------------------
def test_negative_camber_raises_the_cornering_limit(vehicle, tyre, envelope):
    """The outer wheel leans out with body roll (kinematics: roll camber below 1 deg/deg) and
    the tyre's grip peaks near -1 deg inclination (tyre README): static negative camber
    puts the loaded tyre closer to its best, so ay_max rises."""
    cambered = envelope_with(vehicle, tyre, {"front.static_camber_deg": -1.5,
                                             "rear.static_camber_deg": -1.5})  # fmt: skip
    assert cambered.ay_max(10.0) > envelope.ay_max(10.0)


def test_higher_pressure_lowers_grip(vehicle, tyre, envelope):
    """Tyre targets: 70 -> 100 kPa shrinks the contact patch and lowers peak grip."""
    hard = envelope_with(vehicle, tyre, {"front.tyre_pressure_kpa": 100.0,
                                         "rear.tyre_pressure_kpa": 100.0})  # fmt: skip
    assert hard.ay_max(10.0) < envelope.ay_max(10.0)


def test_brake_balance_moves_the_braking_limit(vehicle, tyre):
    """Fixed brake balance on the FSAE road (0.75): braking at ~1.8 g puts about
    0.5 + 1.8 x 0.25 / 1.55 = 0.79 of the load on the front axle. Below that share the rear
    locks first, so more front balance brakes harder; beyond it the fronts lock first."""
    decel = {
        balance: envelope_with(
            vehicle, tyre, {"brake_balance_front": balance}, 0.75
        ).ax_brake_m_per_s2["left"][5, 0]
        for balance in (0.5, 0.62, 0.78, 0.85)
    }
    assert decel[0.5] < decel[0.62] < decel[0.78]
    assert decel[0.85] < decel[0.78]


def test_stiffer_front_roll_moves_load_transfer_forward(vehicle, tyre, car):
    """A shorter front anti-roll lever stiffens the front in roll (source model): more of the
    elastic transfer goes to the front axle (docs/procedures.md, Quasi-static lap)."""
    setup = vehicle.setup.with_values({"front.arb_rocker_lever_m": 0.03})
    stiff = QuasiStaticCar.from_vehicle(vehicle.with_setup(setup), tyre=tyre)
    assert (
        stiff.suspension.front.roll_stiffness_nm_per_rad
        > car.suspension.front.roll_stiffness_nm_per_rad
    )
    base = car.corner_states(10.0, 0.0, 15.0)["fz_n"]
    new = stiff.corner_states(10.0, 0.0, 15.0)["fz_n"]
    assert new[1] - new[0] > base[1] - base[0]
    assert new[3] - new[2] < base[3] - base[2]
