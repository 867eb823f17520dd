"""Static equilibrium: loads sum to the weight, split by the centre of mass, alignment."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from fsae_mbs.cli import main
from fsae_mbs.mbs import solve_static
from fsae_mbs.units import G


def test_loads_sum_to_weight_and_split_by_centre_of_mass(reference_vehicle):
    static = solve_static(reference_vehicle)
    weight = reference_vehicle.mass.total_mass_kg * G
    assert static.total_fz_n == pytest.approx(weight, rel=1e-3)  # issue: within 0.1 %
    axles = reference_vehicle.static_axle_loads_n(G)  # lever rule on the centre of mass
    fz = {code: w["fz_n"] for code, w in static.wheels.items()}
    assert fz["fl"] + fz["fr"] == pytest.approx(axles["front"], rel=1e-3)
    assert fz["fl"] == pytest.approx(fz["fr"], rel=1e-6)  # centre of mass on the centreline
    # design position is the static position: the suspension sits at zero travel
    for wheel in static.wheels.values():
        assert abs(wheel["wheel_travel_mm"]) < 1e-3
    # ride heights: the tabulated ride_height points (151 / 131 mm) on tyres loaded
    # to the static corner load give the design loaded radius (tyre file: 232.45 mm)
    assert static.axles["front"]["ride_height_mm"] == pytest.approx(151.0, abs=0.01)
    assert static.axles["rear"]["ride_height_mm"] == pytest.approx(131.0, abs=0.01)
    assert all(p > 0.0 for p in static.preloads_n)  # coil springs in compression


def test_offset_centre_of_mass_moves_load(reference_vehicle):
    """Centre of mass 40 mm left and 100 mm forward: the split follows the moments."""
    mass = reference_vehicle.mass
    centre = mass.centre_of_mass_m + np.array([0.10, 0.04, 0.0])
    car = dataclasses.replace(
        reference_vehicle, mass=dataclasses.replace(mass, centre_of_mass_m=centre)
    )
    static = solve_static(car)
    fz = {code: w["fz_n"] for code, w in static.wheels.items()}
    weight = mass.total_mass_kg * G
    assert sum(fz.values()) == pytest.approx(weight, rel=1e-3)
    axles = car.static_axle_loads_n(G)
    assert fz["fl"] + fz["fr"] == pytest.approx(axles["front"], rel=5e-3)
    track_f, track_r = car.front.track_m, car.rear.track_m
    # moments about the centreline: sum Fz y = W y_cg (contact points at the half tracks)
    moment = (fz["fl"] - fz["fr"]) * track_f / 2 + (fz["rl"] - fz["rr"]) * track_r / 2
    assert moment == pytest.approx(weight * 0.04, rel=0.02)


def test_static_camber_and_toe_equal_the_setup(reference_vehicle):
    setup = reference_vehicle.setup.with_values(
        {"front.static_camber_deg": -1.5, "rear.static_camber_deg": -1.0,
         "front.static_toe_deg": -0.2, "rear.static_toe_deg": 0.3}
    )  # fmt: skip
    static = solve_static(reference_vehicle.with_setup(setup))
    for code, wheel in static.wheels.items():
        camber, toe = (-1.5, -0.2) if code[0] == "f" else (-1.0, 0.3)
        assert wheel["camber_deg"] == pytest.approx(camber, abs=1e-3)
        assert wheel["toe_deg"] == pytest.approx(toe, abs=1e-3)


def test_downforce_at_speed_loads_the_axles_by_the_centre_of_pressure(reference_vehicle):
    aero = reference_vehicle.aero
    speed = 20.0
    static = solve_static(reference_vehicle, speed_m_per_s=speed)
    downforce = aero.downforce_n(speed)  # 0.5 rho ClA v^2 = 720 N
    weight = reference_vehicle.mass.total_mass_kg * G
    assert static.total_fz_n == pytest.approx(weight + downforce, rel=1e-3)
    front = static.wheels["fl"]["fz_n"] + static.wheels["fr"]["fz_n"]
    expected = reference_vehicle.static_axle_loads_n(G)["front"]
    expected += aero.centre_of_pressure_front * downforce
    assert front == pytest.approx(expected, rel=0.01)
    assert static.axles["front"]["ride_height_mm"] < 151.0  # the car squats


def test_cli_static_json(capsys):
    from support import REFERENCE_CAR

    assert main(["static", str(REFERENCE_CAR), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert set(report["wheels"]) == {"fl", "fr", "rl", "rr"}
    assert set(report["wheels"]["fl"]) >= {"fz_n", "camber_deg", "toe_deg"}
    assert set(report["axles"]) == {"front", "rear"}
    assert report["total_fz_n"] == pytest.approx(275.0 * G, rel=1e-3)
    assert math.isfinite(report["axles"]["front"]["ride_height_mm"])
    assert report["status"] == "passed" and report["road_friction"] == 0.75  # vehicle.toml
    assert main(["static", str(REFERENCE_CAR)]) == 0
    table = capsys.readouterr().out
    assert "ride height front" in table and "fl" in table


def test_static_outcome_reports_an_unassemblable_car_as_an_error(reference_vehicle):
    """A static camber of -69 deg is beyond any shim the linkage takes (as test_bad_input):
    the outcome is an error with the assembly error's words, not an exception."""
    import dataclasses

    from fsae_mbs.mbs.static import run_static
    from fsae_mbs.result import Status

    setup = reference_vehicle.setup
    bad = setup.replace(front=dataclasses.replace(setup.front, static_camber_rad=-1.2))
    outcome = run_static(reference_vehicle.with_setup(bad))
    assert outcome.status is Status.ERROR
    assert "alignment" in outcome.reason or "assemble" in outcome.reason
