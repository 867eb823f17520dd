"""Minimum-lap-time optimal control: physics checks and failure reporting.

- On a circle the optimal-control speed equals the steady-state limit of the same model.
- Left and right circles give the same lap (the car is symmetric).
- On the AMZ FSG track (tests/data/tracks) the optimal lap is not slower than the
  quasi-static lap on the centreline, and no tyre works beyond its own friction peak.
- Freed set-up parameters never lose time against the set-up, and warm starts help.
- A solve that fails returns IPOPT's status and the last iterate, never a lap time.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from support import reference_data

pytest.importorskip("casadi")

from fsae_mbs.errors import InputError  # noqa: E402
from fsae_mbs.lapsim.lap import simulate_lap  # noqa: E402
from fsae_mbs.ocp.car import car_from_vehicle, fit_metamodels  # noqa: E402
from fsae_mbs.ocp.problem import MinimumLapTimeProblem, solve_min_lap_time  # noqa: E402
from fsae_mbs.ocp.result import OcpSolveError  # noqa: E402
from fsae_mbs.ocp.settings import (  # noqa: E402
    PARAMETER_KEYS,
    OcpSettings,
    StaticParameterBounds,
)
from fsae_mbs.track import Track, load_track  # noqa: E402
from fsae_mbs.vehicle.folder import load_vehicle  # noqa: E402

REPO = Path(__file__).resolve().parents[3]
FSG = reference_data("tracks", "amz_fssim_FSG_centreline.csv")


@pytest.fixture(scope="module")
def vehicle():
    """The reference car on the tyre's test surface (road 1.0), as these checks were made."""
    return load_vehicle(REPO / "vehicles" / "fsae_reference").on_road(1.0)


@pytest.fixture(scope="module")
def models(vehicle):
    return fit_metamodels(vehicle)


def _circle_problem(vehicle, models, radius=15.0, left=True, **settings):
    track = Track.circle(radius, step_m=1.0, left=left, half_width_m=0.75)
    return MinimumLapTimeProblem(
        car_from_vehicle(vehicle, metamodels=models), track, OcpSettings(step_m=2.0, **settings)
    )


@pytest.mark.parametrize(
    ("radius", "scheme"), [(15.0, "trapezoidal"), (40.0, "trapezoidal"), (15.0, "radau")]
)
def test_circle_speed_equals_steady_state_limit(vehicle, models, radius, scheme):
    problem = _circle_problem(vehicle, models, radius, scheme=scheme, radau_degree=2)
    result = problem.solve()
    assert result.success, result.message
    states = result.states
    path_speed = states["vx"] * np.cos(states["xi"]) - states["vy"] * np.sin(states["xi"])
    assert np.ptp(path_speed) < 1e-5 * path_speed.mean()  # steady: one speed all round
    offset = float(np.mean(states["n"]))
    steady = problem.steady_state_limit(1.0 / radius, offset_m=offset)
    assert steady["success"], steady["solver_status"]
    assert path_speed.mean() == pytest.approx(steady["speed_m_per_s"], rel=1e-5)
    # the lap is the path length over that speed
    path_length = 2 * np.pi * (radius - offset)
    # 5e-6: the speed is one all round to 1e-5 (above); the Radau case with the corrected
    # anti-roll law lands at 2.4e-6
    assert result.lap_time_s == pytest.approx(path_length / path_speed.mean(), rel=5e-6)


def test_left_and_right_circles_mirror(vehicle, models):
    left = _circle_problem(vehicle, models, left=True).solve()
    right = _circle_problem(vehicle, models, left=False).solve()
    assert left.success and right.success
    assert right.lap_time_s == pytest.approx(left.lap_time_s, rel=1e-7)
    assert np.mean(right.states["n"]) == pytest.approx(-np.mean(left.states["n"]), abs=1e-6)
    assert np.mean(right.controls["delta"]) == pytest.approx(-np.mean(left.controls["delta"]))
    assert np.mean(right.controls["fz_fl"]) == pytest.approx(np.mean(left.controls["fz_fr"]))


def test_iteration_limit_returns_status_and_iterate_not_a_lap_time(vehicle, models):
    problem = _circle_problem(vehicle, models, max_iterations=2)
    result = problem.solve()
    assert not result.success
    assert result.solver_status == "Maximum_Iterations_Exceeded"
    assert result.lap_time_s is None and np.isfinite(result.best_iterate_lap_time_s)
    assert (
        "Maximum_Iterations_Exceeded" in result.message and "not an optimal lap" in result.message
    )
    assert result.summary()["lap_time_s"] is None
    track = Track.circle(15.0, step_m=1.0, half_width_m=0.75)
    with pytest.raises(OcpSolveError) as error:
        solve_min_lap_time(
            vehicle, track, settings=OcpSettings(step_m=2.0, max_iterations=2), metamodels=models
        )
    assert error.value.partial.solver_status == "Maximum_Iterations_Exceeded"


def test_infeasible_bounds_are_reported(vehicle, models):
    """A minimum speed above the circle's steady limit (about 19.5 m/s) cannot be met."""
    result = _circle_problem(vehicle, models, min_speed_m_per_s=30.0).solve()
    assert not result.success and result.lap_time_s is None
    assert result.solver_status != "Solve_Succeeded"
    assert result.constraint_violation > 1e-3


def test_track_narrower_than_the_car_is_an_input_error(vehicle, models):
    track = Track.circle(15.0, step_m=1.0, half_width_m=0.5)  # the car is about 1.34 m wide
    with pytest.raises(InputError, match="narrower than the car"):
        MinimumLapTimeProblem(
            car_from_vehicle(vehicle, metamodels=models), track, OcpSettings(step_m=2.0)
        )


def test_unknown_free_group_is_an_input_error(vehicle, models):
    with pytest.raises(InputError, match="unknown free parameter group"):
        _circle_problem(vehicle, models).solve(free=("camber",))


@pytest.fixture(scope="module")
def fsg(vehicle, models):
    track = load_track(FSG, step_m=1.0)
    problem = MinimumLapTimeProblem(
        car_from_vehicle(vehicle, metamodels=models), track, OcpSettings(step_m=2.0)
    )
    quasi_static = simulate_lap(vehicle, problem.track)
    baseline = problem.solve(initial_guess=quasi_static)
    return problem, quasi_static, baseline


def test_fsg_optimal_lap_beats_quasi_static_centreline_lap(fsg):
    problem, quasi_static, baseline = fsg
    assert baseline.success, baseline.message
    assert baseline.lap_time_s < quasi_static.lap_time_s
    assert baseline.regularisation_s < 1e-3 * baseline.lap_time_s  # penalty does not steer it
    # the racing line stays on the track with the car's half width
    half = problem.car.half_width_m
    left = problem.track.interpolate(baseline.s_m, problem.track.width_left_m) - half
    right = problem.track.interpolate(baseline.s_m, problem.track.width_right_m) - half
    assert np.all(baseline.states["n"] <= left + 1e-6)
    assert np.all(baseline.states["n"] >= -right - 1e-6)


def test_drive_brake_switch_width_is_numerics_not_physics(fsg, vehicle, models):
    """The FSAE car's 30 N switch (ocp/car.py, chosen for IPOPT's sake) against the
    narrower 10 N: the same lap to 0.1 % (measured here, FSG at 2 m on the test surface:
    15.9201 s against 15.9199 s, in 61 and 168 iterations; at 1 m on the 0.75 road 16.8157 s
    against 16.8150 s)."""
    problem, quasi_static, baseline = fsg
    model = car_from_vehicle(vehicle, metamodels=models)
    assert model.car.drive_split_smoothing_n == 30.0
    narrow = dataclasses.replace(
        model, car=dataclasses.replace(model.car, drive_split_smoothing_n=10.0)
    )
    other = MinimumLapTimeProblem(narrow, problem.track, problem.settings)
    result = other.solve(initial_guess=quasi_static)
    assert result.success, result.message
    assert result.lap_time_s == pytest.approx(baseline.lap_time_s, rel=1e-3)


def _combined_friction(tyre, loads):
    """Largest resultant force / load of the numpy tyre over combined slip, at each load."""
    kappa, alpha = np.meshgrid(np.linspace(-0.3, 0.3, 61), np.radians(np.linspace(-16, 16, 65)))
    best = []
    for fz in loads:
        out = tyre.evaluate(fz=fz, kappa=kappa, alpha=alpha)
        best.append(np.max(np.hypot(out.fx, out.fy)) / fz)
    return np.array(best)


def test_fsg_tyres_stay_within_what_the_tyre_can_give(fsg, vehicle):
    """Physical plausibility: no tyre's resultant force exceeds the most the same (numpy)
    tyre gives at its load anywhere on a combined-slip grid (1 % for the grid), and the
    car's acceleration is within the best friction of four such tyres."""
    problem, _, baseline = fsg
    tyre = vehicle.tyre.with_road_friction(problem.car_model.road_friction)
    load_grid = np.linspace(50.0, 3000.0, 30)
    friction = _combined_friction(tyre, load_grid)
    for code in ("fl", "fr", "rl", "rr"):
        fz = baseline.controls[f"fz_{code}"]
        force = np.hypot(baseline.channels[f"fx_{code}"], baseline.channels[f"fy_{code}"])
        assert np.all(force <= 1.01 * np.interp(fz, load_grid, friction) * fz)
    loads = sum(baseline.controls[f"fz_{c}"] for c in ("fl", "fr", "rl", "rr"))
    acceleration = np.hypot(baseline.channels["ax"], baseline.channels["ay"])
    assert np.all(acceleration <= friction.max() * loads / problem.car.mass_kg)


def test_free_parameters_never_lose_time_and_stay_in_bounds(fsg):
    problem, quasi_static, baseline = fsg
    tuned = problem.solve(free=("ride_height", "spring_rate"), warm_start=baseline)
    assert tuned.success, tuned.message
    assert tuned.lap_time_s <= baseline.lap_time_s + 1e-6
    low, high = StaticParameterBounds().as_arrays()
    values = np.array([tuned.parameters[key] for key in PARAMETER_KEYS])
    assert np.all(values >= low - 1e-9) and np.all(values <= high + 1e-9)
    assert set(tuned.free_parameters) == set(PARAMETER_KEYS)


def test_warm_started_study_needs_fewer_iterations_than_cold_solves(fsg):
    problem, quasi_static, baseline = fsg
    case = {"spring_rate_offset_front_n_per_m": 8000.0, "ride_height_offset_rear_m": 0.004}
    warm = problem.study([{}, case], initial_guess=quasi_static)
    cold = problem.solve(parameters=case, initial_guess=quasi_static)
    assert all(result.success for result in warm) and cold.success
    # the problem is non-convex: the cold solve may stop in a local optimum (measured 10 ms
    # slower on this grid); the warm start must not find a worse one
    assert warm[1].lap_time_s <= cold.lap_time_s + 5e-3
    assert warm[1].iterations < cold.iterations
    assert warm[1].parameters["spring_rate_offset_front_n_per_m"] == pytest.approx(8000.0)


def test_open_straight_matches_the_quasi_static_acceleration(vehicle, models):
    """On a 120 m straight from 10 m/s both models are drive-limited with the same drive
    force and rotating inertia (the lap room's drive model), so the times agree closely;
    the quasi-static run also loses the gear-shift torque cuts, so it is not faster."""
    track = Track.straight(120.0, step_m=1.0, half_width_m=1.5)
    problem = MinimumLapTimeProblem(
        car_from_vehicle(vehicle, metamodels=models), track, OcpSettings(step_m=2.0)
    )
    quasi_static = simulate_lap(vehicle, problem.track, start_speed_m_per_s=10.0)
    result = problem.solve(initial_guess=quasi_static, start_speed_m_per_s=10.0)
    assert result.success, result.message
    assert result.states["vx"][0] == pytest.approx(10.0)
    assert result.lap_time_s <= quasi_static.lap_time_s
    assert result.lap_time_s == pytest.approx(quasi_static.lap_time_s, rel=0.02)
    # On a straight every lateral offset laps alike (drive-limited throughout with the
    # calibrated engine), so the offset is free: the car stays on the track wherever it
    # settles. (With the calibrated engine the solver turns up to 0.054 rad off the line
    # in the first metres and settles 0.33 m aside: noted as open in the OCP's issue.)
    assert np.max(np.abs(result.states["n"])) < 1.5 - problem.car_model.car.half_width_m
