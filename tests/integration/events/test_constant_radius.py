"""The constant-radius test (ISO 4138 constant-radius method) on the tests' bicycle plant.

A plant made linear over the test's range (friction x 10, tyre stiffness factor B / 10: the
same cornering stiffness, ten times the linear range) has the closed-form gradient of a
linear bicycle (the plant's axle tyre has cornering stiffness mu C B Fz; tests/plant.py):

    K_us = W_f / C_f - W_r / C_r = (1 - 1 / rear_factor) / (mu C B)   (rad/g),

and the plant splits its lateral load transfer equally between the axles (LLTD 0.5).
The direction test: more front cornering stiffness gives a smaller K_us.
"""

import pytest
from plant import PlantParameters
from plant_backend import PlantBackend
from support import REFERENCE_CAR

from fsae_mbs import load_vehicle
from fsae_mbs.events.constant_radius import ConstantRadiusTest
from fsae_mbs.events.registry import entry, run_event
from fsae_mbs.result import Status

LINEAR = dict(friction=15.0, stiffness_b_per_rad=3.0, rear_stiffness_factor=2.0)
TAU_S = PlantParameters().steering_ratio


def linear_plant_k_us(road_friction: float, **overrides) -> float:
    p = PlantParameters(**{**LINEAR, **overrides})
    front = p.friction * road_friction * p.shape_c * p.stiffness_b_per_rad  # C_f / W_f, 1/rad
    return (1.0 - 1.0 / p.rear_stiffness_factor) / front


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(REFERENCE_CAR)


def test_registry_runs_it_after_the_ackermann_test_with_its_tau_s():
    event = entry("constant-radius")
    assert event.module == "fsae_mbs.events.constant_radius"
    assert [(i.option, i.event, i.key) for i in event.inputs] == [("tau_s", "ackermann", "tau_s")]


def test_k_us_of_the_linear_plant(vehicle, tmp_path):
    outcome = run_event(
        "constant-radius", vehicle, quick=True, backend=PlantBackend(**LINEAR), tau_s=TAU_S
    )
    outcome.save(tmp_path)
    summary = outcome.summary
    assert outcome.status is Status.PASSED, outcome.reason
    expected = linear_plant_k_us(vehicle.road_friction)
    # within 3 %: the ramp's longitudinal load transfer and the tyres' residual curvature
    assert summary["k_us_rad_per_g"] == pytest.approx(expected, rel=0.03)
    assert (
        summary["k_us_low_rad_per_g"] < summary["k_us_rad_per_g"] < summary["k_us_high_rad_per_g"]
    )
    assert summary["lltd_front"] == pytest.approx(0.5, abs=1e-9)
    assert summary["radius_m"] == ConstantRadiusTest().radius_m
    speeds = [p["speed_kph"] for p in summary["points"]]
    assert speeds == sorted(speeds) and speeds[-1] > 2 * speeds[0]  # the speed rose
    assert (tmp_path / "constant_radius.png").stat().st_size > 1000


@pytest.mark.slow  # two constant-radius tests
def test_more_front_cornering_stiffness_gives_less_understeer(vehicle):
    found = {}
    for front_factor in (1.0, 1.25):  # front stiffness x factor, rear unchanged
        parameters = dict(
            LINEAR, stiffness_b_per_rad=3.0 * front_factor, rear_stiffness_factor=2.0 / front_factor
        )
        outcome = run_event(
            "constant-radius", vehicle, quick=True, backend=PlantBackend(**parameters), tau_s=TAU_S
        )
        assert outcome.passed, outcome.reason
        found[front_factor] = outcome.summary["k_us_rad_per_g"]
    assert found[1.25] < found[1.0]
    # and by the amount of the closed form (W_f / C_f falls by 1 / 1.25)
    expected = linear_plant_k_us(
        vehicle.road_friction, stiffness_b_per_rad=3.75, rear_stiffness_factor=1.6
    )
    assert found[1.25] == pytest.approx(expected, rel=0.05)
