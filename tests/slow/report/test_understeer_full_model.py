"""The understeer report's runs on the full multibody model (quick variants), checking
physics and the budget's bookkeeping:

- every run passes; the budget's parts and residual add up to the total, and the residual
  is small against the parts (the channel decomposition explains the rerun's K_us);
- the camber-free rerun runs on its own tyre file (its car hash differs);
- a softer front anti-roll bar (the rocker lever of the lower front roll stiffness in the
  kinematics, whichever way the lever law runs) moves lateral load transfer to the rear
  (lower LLTD front share) and rolls the car more.
"""

import pytest
from support import REFERENCE_CAR

from fsae_mbs import load_vehicle
from fsae_mbs.events.registry import run_event
from fsae_mbs.report.runs import run_setup

mbs = pytest.importorskip("fsae_mbs.mbs")
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(REFERENCE_CAR)


def test_report_runs_pass_and_the_budget_adds_up(vehicle):
    runs = run_setup(vehicle, quick=True)
    assert all(outcome.passed for outcome in runs.outcomes.values()), runs.numbers["reasons"]
    budget = runs.numbers["budget"]
    parts = budget["parts_rad_per_g"]
    assert sum(parts.values()) + budget["residual_rad_per_g"] == pytest.approx(
        budget["total_rad_per_g"]
    )
    gross = sum(abs(value) for value in parts.values())
    assert abs(budget["residual_rad_per_g"]) < 0.25 * gross
    # the compliant steering (800 N m/rad) gives way under the aligning moments: understeer
    assert parts["compliance_steer"] > 0.0
    plain, free = runs.outcomes["constant-radius"], runs.outcomes["constant-radius-no-camber"]
    assert plain.vehicle_hash != free.vehicle_hash
    circle = runs.numbers["constant_radius"]
    assert circle["roll_gradient_deg_per_g"] > 0.0  # rolls outwards (right side down, left turn)
    assert 0.2 < circle["lltd_front"] < 0.8


def test_softer_front_bar_moves_load_transfer_to_the_rear(vehicle):
    from fsae_mbs import axle_metrics

    levers = [
        vehicle.with_setup(vehicle.setup.with_values({"front.arb_rocker_lever_m": lever}))
        for lever in (0.035, 0.065)
    ]
    softer = min(levers, key=lambda car: axle_metrics(car, "front")["roll_stiffness_nm_per_deg"])
    baseline_stiffness = axle_metrics(vehicle, "front")["roll_stiffness_nm_per_deg"]
    assert axle_metrics(softer, "front")["roll_stiffness_nm_per_deg"] < baseline_stiffness
    found = {}
    for name, car in (("baseline", vehicle), ("softer", softer)):
        outcome = run_event("constant-radius", car, quick=True)
        assert outcome.passed, outcome.reason
        found[name] = outcome.summary
    assert found["softer"]["lltd_front"] < found["baseline"]["lltd_front"]
    assert found["softer"]["roll_gradient_deg_per_g"] > found["baseline"]["roll_gradient_deg_per_g"]
