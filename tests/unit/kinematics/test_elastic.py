"""Elastic axle model: normal loads -> ride height and roll.

References: the design position at the static corner loads (docs/fsae_reference.md:
ride-height points at z = 151 mm front, 131 mm rear; static loads from the centre of
mass); ISO 8855 roll sign; and, for a small antisymmetric load, the series roll stiffness
of suspension and tyres, K = 1 / (1 / K_susp + 1 / (0.5 k_tyre t^2)) with
K_susp = 0.5 K_w t^2 + bar, plus the preload term F0 dMR/dz of a rising-rate linkage.
"""

from __future__ import annotations

import numpy as np
import pytest

from fsae_mbs.errors import InputError
from fsae_mbs.kinematics import (
    CornerKinematics,
    axle_ride_height_and_roll,
    roll_stiffness,
    static_corner_load_n,
    sweep_roll,
)
from fsae_mbs.units import G

RIDE_HEIGHT_POINT_M = {"front": 0.151, "rear": 0.131}  # docs/fsae_reference.md, ride_height z


@pytest.mark.parametrize("axle", ["front", "rear"])
def test_static_loads_give_the_design_position(reference_vehicle, axle):
    load = static_corner_load_n(reference_vehicle, axle)
    assert load == pytest.approx(275.0 * G / 4.0)  # 50/50 car (docs/fsae_reference.md)
    ride, roll = axle_ride_height_and_roll(reference_vehicle, axle, load, load)
    assert ride == pytest.approx(RIDE_HEIGHT_POINT_M[axle], abs=1e-9)
    assert abs(roll) < 1e-12


@pytest.mark.parametrize("axle", ["front", "rear"])
def test_mirror_and_sign_of_roll(reference_vehicle, axle):
    ride_a, roll_a = axle_ride_height_and_roll(reference_vehicle, axle, 400.0, 950.0)
    ride_b, roll_b = axle_ride_height_and_roll(reference_vehicle, axle, 950.0, 400.0)
    assert roll_a > 0.0  # more load on the right: right side down, positive (ISO 8855)
    assert roll_b == pytest.approx(-roll_a, rel=1e-9)
    assert ride_b == pytest.approx(ride_a, abs=1e-12)


def test_heave_lowers_the_car_less_with_stiffer_springs(reference_vehicle):
    load = static_corner_load_n(reference_vehicle, "front")
    extra = 300.0
    soft = axle_ride_height_and_roll(reference_vehicle, "front", load + extra, load + extra)
    stiff = axle_ride_height_and_roll(
        reference_vehicle, "front", load + extra, load + extra, spring_rate_n_per_m=1.2e5
    )
    heave = axle_ride_height_and_roll(
        reference_vehicle, "front", load + extra, load + extra, heave_rate_n_per_m=5e4
    )
    drop = {name: RIDE_HEIGHT_POINT_M["front"] - value[0]
            for name, value in (("soft", soft), ("stiff", stiff), ("heave", heave))}  # fmt: skip
    assert 0.0 < drop["stiff"] < drop["soft"] and 0.0 < drop["heave"] < drop["soft"]
    for _, roll in (soft, stiff, heave):
        assert abs(roll) < 1e-12


def test_heave_spring_barely_changes_roll(reference_vehicle):
    load = static_corner_load_n(reference_vehicle, "rear")
    _, roll = axle_ride_height_and_roll(reference_vehicle, "rear", load - 200, load + 200)
    _, with_heave = axle_ride_height_and_roll(
        reference_vehicle, "rear", load - 200, load + 200, heave_rate_n_per_m=5e4
    )
    assert with_heave == pytest.approx(roll, rel=0.02)


@pytest.mark.parametrize("axle", ["front", "rear"])
def test_small_roll_matches_series_roll_stiffness(reference_vehicle, axle):
    vehicle = reference_vehicle
    load = static_corner_load_n(vehicle, axle)
    delta = 20.0
    _, roll = axle_ride_height_and_roll(vehicle, axle, load - delta, load + delta)
    track = vehicle.axle(axle).track_m
    moment = delta * track
    # Suspension: rates (springs + bar) plus the preload term of the rising motion ratio.
    corner = CornerKinematics(vehicle, axle, "left")
    h = 1e-5
    sweep = corner.sweep_bump(np.array([-h, 0.0, h]))
    mr = sweep["spring_motion_ratio"]
    dmr_dz = (mr[2] - mr[0]) / (2.0 * h)
    preload = (load - vehicle.mass.unsprung_mass_per_corner_kg * G) / mr[1]
    rolled = sweep_roll(vehicle, axle, np.array([-1e-4, 1e-4]))
    travel_per_roll = np.diff(rolled["right"]["travel_mm"])[0] * 1e-3 / 2e-4
    k_susp = roll_stiffness(vehicle, axle)["total"] + 2.0 * preload * dmr_dz * travel_per_roll**2
    k_tyre = vehicle.tyre.vertical_stiffness(vehicle.setup.axle(axle).tyre_pressure_pa)
    k_series = 1.0 / (1.0 / k_susp + 1.0 / (0.5 * k_tyre * track**2))
    # 1.5 %: with its soft bar (20 mm pick-up radius) the rear rolls 3 mrad here, and what
    # this linear sum of rates leaves out is then about 1 % of the roll
    assert roll == pytest.approx(moment / k_series, rel=0.015)


def test_vectorised_and_scalar_agree(reference_vehicle):
    fl = np.array([[500.0, 600.0], [700.0, 800.0]])
    fr = np.array([[800.0, 700.0], [600.0, 500.0]])
    ride, roll = axle_ride_height_and_roll(reference_vehicle, "front", fl, fr)
    assert ride.shape == (2, 2) and roll.shape == (2, 2)
    one = axle_ride_height_and_roll(reference_vehicle, "front", 700.0, 600.0)
    assert isinstance(one[0], float)
    assert ride[1, 0] == pytest.approx(one[0], abs=1e-12)
    assert roll[1, 0] == pytest.approx(one[1], abs=1e-12)
    rates = np.array([4e4, 6e4, 8e4])
    ride_k, _ = axle_ride_height_and_roll(reference_vehicle, "front", 900.0, 900.0, rates)
    assert np.all(np.diff(ride_k) > 0.0)  # stiffer springs: less sink under extra load


def test_bad_loads_are_refused(reference_vehicle):
    with pytest.raises(InputError, match="fz_left_n"):
        axle_ride_height_and_roll(reference_vehicle, "front", -10.0, 600.0)
    with pytest.raises(InputError, match="wheel travel"):
        axle_ride_height_and_roll(reference_vehicle, "front", 1.0e5, 1.0e5)


@pytest.mark.parametrize("heave_rate", [0.0, 4e4])
def test_small_heave_matches_series_ride_rate(reference_vehicle, heave_rate):
    """Chassis sink = dF / K_w,eff + dF / k_tyre, with K_w,eff = k MR^2 + F0 dMR/dz
    + k_heave MR^2 / 2 (the third spring sees the mean compression of both sides)."""
    vehicle, axle = reference_vehicle, "front"
    load, delta = static_corner_load_n(vehicle, axle), 20.0
    ride, _ = axle_ride_height_and_roll(
        vehicle, axle, load + delta, load + delta, heave_rate_n_per_m=heave_rate
    )
    h = 1e-5
    mr = CornerKinematics(vehicle, axle, "left").sweep_bump(np.array([-h, 0.0, h]))[
        "spring_motion_ratio"
    ]
    preload = (load - vehicle.mass.unsprung_mass_per_corner_kg * G) / mr[1]
    k = vehicle.setup.front.spring_rate_n_per_m
    wheel_rate = k * mr[1] ** 2 + preload * (mr[2] - mr[0]) / (2.0 * h)
    wheel_rate += 0.5 * heave_rate * mr[1] ** 2
    k_tyre = vehicle.tyre.vertical_stiffness(vehicle.setup.front.tyre_pressure_pa)
    expected = delta / wheel_rate + delta / k_tyre
    assert RIDE_HEIGHT_POINT_M[axle] - ride == pytest.approx(expected, rel=0.01)


def test_static_camber_setup_keeps_the_design_ride_height(reference_vehicle):
    setup = reference_vehicle.setup.with_values({"rear.static_camber_deg": -3.0})
    vehicle = reference_vehicle.with_setup(setup)
    load = static_corner_load_n(vehicle, "rear")
    ride, roll = axle_ride_height_and_roll(vehicle, "rear", load, load)
    assert ride == pytest.approx(RIDE_HEIGHT_POINT_M["rear"], abs=1e-9) and abs(roll) < 1e-12


def test_large_symmetric_load_balances_spring_and_bump_stop(reference_vehicle):
    """2000 N per front wheel compresses the coil-over past the bump-stop clearance
    (vehicle.toml: 20 mm, 300 kN/m); at the solved travel the linkage's own motion ratio
    (CornerKinematics) must balance (F0 + k s + k_stop (s - c)) MR = Fz - m_u g."""
    from fsae_mbs.kinematics import elastic_model

    vehicle, load = reference_vehicle, 2000.0
    result = elastic_model(vehicle, "front").solve(load, load)
    travel = float(result["travel_left_m"])
    corner = CornerKinematics(vehicle, "front", "left")
    at = corner.solve(travel)
    s = float(at["spring_compression_mm"]) * 1e-3
    stops = vehicle.front.end_stops
    assert s > stops.bump_clearance_m  # the stop is engaged
    design_ratio = float(corner.solve(0.0)["spring_motion_ratio"])
    sprung_static = (
        static_corner_load_n(vehicle, "front") - vehicle.mass.unsprung_mass_per_corner_kg * G
    )
    preload = sprung_static / design_ratio
    force = (preload + vehicle.setup.front.spring_rate_n_per_m * s
             + stops.bump_rate_n_per_m * (s - stops.bump_clearance_m))  # fmt: skip
    unsprung_weight = vehicle.mass.unsprung_mass_per_corner_kg * G
    # Zero roll: the load acts along the wheel-centre travel (z), one to one.
    assert force * float(at["spring_motion_ratio"]) == pytest.approx(
        load - unsprung_weight, rel=2e-3
    )
