"""The optimal-control and quasi-static layers on one path.

The OCP car held on the centreline (``OcpSettings(centreline=True)``) drives the path of
the quasi-static lap; with one physics in both (camber with roll and travel and the
roll-centre load transfer of the quasi-static car's suspension summary, ocp/car.py
``axle_geometry``, on by default; the yaw moment of the rear drive split in both) the two
laps should agree within 2 % on FSG. Measured (road 0.75, the CLI's 1 m grid): 20.251 s
OCP against 20.630 s quasi-static, 1.84 % (0.5 m grid: 20.263 s, so 1 m is converged to
0.06 %; a 2 m grid is not: 20.148 s, its steps smooth the chicanes' yaw transients).
Where the rest lies: docs/validation.md, Layer agreement.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from support import reference_data

pytest.importorskip("casadi")

from fsae_mbs.lapsim.lap import simulate_lap  # noqa: E402
from fsae_mbs.ocp.car import car_from_vehicle  # noqa: E402
from fsae_mbs.ocp.problem import MinimumLapTimeProblem  # noqa: E402
from fsae_mbs.ocp.settings import OcpSettings  # noqa: E402
from fsae_mbs.track import load_track  # noqa: E402
from fsae_mbs.vehicle.folder import load_vehicle  # noqa: E402

REPO = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def centreline_laps():
    vehicle = load_vehicle(REPO / "vehicles" / "fsae_reference")
    track = load_track(reference_data("tracks", "amz_fssim_FSG_centreline.csv"), step_m=1.0)
    quasi_static = simulate_lap(vehicle, track)
    problem = MinimumLapTimeProblem(
        car_from_vehicle(vehicle), track, OcpSettings(step_m=1.0, centreline=True)
    )
    result = problem.solve(initial_guess=quasi_static)
    assert result.success, result.message
    return quasi_static.lap_time_s, result


@pytest.mark.slow
def test_centreline_ocp_stays_on_the_centreline(centreline_laps):
    _, result = centreline_laps
    assert abs(result.states["n"]).max() <= 0.01 + 1e-9


@pytest.mark.slow
def test_centreline_ocp_is_not_slower_than_the_quasi_static_lap(centreline_laps):
    """The OCP optimises the same path's controls: it may not lose to the quasi-static
    car's rule-based speed profile (beyond its grid error, 0.1 % at 1 m)."""
    quasi_static, result = centreline_laps
    assert result.lap_time_s <= 1.001 * quasi_static


@pytest.mark.slow
def test_centreline_ocp_within_two_percent_of_quasi_static(centreline_laps):
    quasi_static, result = centreline_laps
    assert result.lap_time_s == pytest.approx(quasi_static, rel=0.02)
