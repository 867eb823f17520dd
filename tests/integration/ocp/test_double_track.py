"""The double-track template: the F1 car of Perantoni & Limebeer (2014) as data.

- The loader returns the FSAE Vehicle for a multibody folder and a DoubleTrackVehicle for
  ``template = "double_track"``, and refuses a folder that lacks a key, naming it.
- The heave-spring meta-model, turned into ISO axes, gives the published front static
  ride height at the static loads (-14.3 mm in the source's axes, heave_spring_case.toml).
- The ride-height aero map expanded about the static ride heights keeps the source's
  polynomial values at other ride heights.
- On a circle the OCP speed equals the steady-state limit of the same model.
- Case A solves on a coarse Catalunya grid (slow).
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from support import reference_data

from fsae_mbs.errors import InputError
from fsae_mbs.vehicle import Vehicle
from fsae_mbs.vehicle.double_track import DoubleTrackVehicle, load_heave_spring_case
from fsae_mbs.vehicle.folder import load_vehicle

REPO = Path(__file__).resolve().parents[3]
F1 = REPO / "vehicles" / "f1_limebeer2014"


@pytest.fixture(scope="module")
def f1():
    return load_vehicle(F1)


def test_template_dispatch(f1):
    assert isinstance(f1, DoubleTrackVehicle)
    assert isinstance(load_vehicle(REPO / "vehicles" / "fsae_reference"), Vehicle)
    # the published numbers (vehicle.toml)
    assert f1.mass_kg == 660.0 and f1.wheelbase_m == pytest.approx(3.4)
    assert f1.max_speed_m_per_s == pytest.approx(380 / 3.6)


@pytest.mark.parametrize(
    ("table", "key"),
    [("mass", "yaw_inertia_kg_m2"), ("tyre", "mu_y2"), ("limits", "max_steer_deg")],
)
def test_incomplete_double_track_folder_is_refused_naming_the_key(tmp_path, table, key):
    folder = tmp_path / "car"
    shutil.copytree(F1, folder)
    file = folder / "vehicle.toml"
    lines = file.read_text().splitlines()
    file.write_text("\n".join(line for line in lines if not line.startswith(f"{key} ")))
    with pytest.raises(InputError) as error:
        load_vehicle(folder)
    assert error.value.key == f"{table}.{key}"
    assert error.value.file == file


def test_heave_metamodel_gives_the_static_front_ride_height():
    pytest.importorskip("casadi")
    from fsae_mbs.ocp.double_track import heave_case_metamodels

    case = load_heave_spring_case(F1)
    front = heave_case_metamodels(case)["front"]
    corner = 0.5 * 660.0 * 9.81 * 1.6 / 3.4  # static front corner load, N
    # ISO ride height (m, up) is minus the source's (mm, down); the case file gives
    # -14.3 mm (the table's rounded coefficients give -14.24 mm)
    assert -1e3 * front.ride_height(corner, corner, 0.0) == pytest.approx(-14.3, abs=0.1)
    # more load on the right wheel rolls the car right side down (positive in ISO)
    assert front.roll(corner - 500.0, corner + 500.0, 0.0) > 0.0


def test_ride_height_aero_map_keeps_the_source_polynomial():
    pytest.importorskip("casadi")
    from fsae_mbs.ocp.double_track import heave_case_aero_map

    case = load_heave_spring_case(F1)
    aero = heave_case_aero_map(case, 1.5)
    dh_f, dh_r = 0.004, -0.012  # ISO changes: front up 4 mm, rear down 12 mm
    h_f, h_r = -0.014 - dh_f, -0.0741 - dh_r  # the source's SAE heights, m
    c_lr = 0.9494 + 1.0 * h_f - 22.2222 * h_r - 222.2222 * h_r**2  # ride_height_aero_map.csv
    assert aero.coefficients(dh_f, dh_r)[1] == pytest.approx(1.5 * c_lr, rel=1e-12)


@pytest.fixture(scope="module")
def plain(f1):
    pytest.importorskip("casadi")
    from fsae_mbs.ocp.double_track import car_from_double_track

    return car_from_double_track(f1)


@pytest.mark.slow  # an IPOPT solve
def test_f1_circle_speed_equals_steady_state_limit(plain):
    from fsae_mbs.ocp.problem import MinimumLapTimeProblem
    from fsae_mbs.ocp.settings import OcpSettings
    from fsae_mbs.track import Track

    radius = 100.0
    track = Track.circle(radius, step_m=5.0, half_width_m=0.5)
    problem = MinimumLapTimeProblem(plain, track, OcpSettings(step_m=10.0))
    result = problem.solve()
    assert result.success, result.message
    states = result.states
    path_speed = states["vx"] * np.cos(states["xi"]) - states["vy"] * np.sin(states["xi"])
    assert np.ptp(path_speed) < 1e-5 * path_speed.mean()
    steady = problem.steady_state_limit(1.0 / radius, offset_m=float(np.mean(states["n"])))
    assert steady["success"], steady["solver_status"]
    assert path_speed.mean() == pytest.approx(steady["speed_m_per_s"], rel=1e-5)
    # downforce lifts the limit above the friction-only speed sqrt(mu g R) at mu_y(Fz1)
    assert path_speed.mean() > np.sqrt(1.8 * 9.81 * radius)


@pytest.mark.slow
def test_heave_case_a_solves_on_coarse_catalunya(f1):
    pytest.importorskip("casadi")
    from fsae_mbs.ocp.double_track import car_from_double_track, heave_case_bounds
    from fsae_mbs.ocp.problem import MinimumLapTimeProblem
    from fsae_mbs.ocp.settings import OcpSettings
    from fsae_mbs.track import load_track

    case = load_heave_spring_case(F1)
    track = load_track(reference_data("tracks", "fastest_lap_catalunya.csv"), step_m=None)
    problem = MinimumLapTimeProblem(
        car_from_double_track(f1, case),
        track,
        OcpSettings(step_m=track.length_m / 150),
        heave_case_bounds(case),
    )
    result = problem.solve()
    assert result.success, result.message
    # a Formula One lap of Catalunya: the mean speed of a car of this power and downforce
    # lies between 150 and 250 km/h
    mean_speed_kph = 3.6 * track.length_m / result.lap_time_s
    assert 150.0 < mean_speed_kph < 250.0
    # the front plank bound (15 mm, closer to the road) holds
    front = -14.0 - 1e3 * result.channels["ride_height_front"]
    assert front.max() <= 15.0 + 1e-3
