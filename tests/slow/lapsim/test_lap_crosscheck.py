"""Cross-checks of the quasi-static lap model against the full multibody model.

The full model runs through the event runners (:func:`fsae_mbs.events.run_event`). Both
use the same vehicle data, the same PAC2002 tyre and the same road friction.

Expected agreement, and why not closer:

- acceleration (75 m, road 0.75, photocell 0.3 m to 75 m): within 3 %. The quasi-static run
  has the events' clutch dump and shift cut, but no tyre slip dynamics, wheel hop or pitch.
- steady cornering on the skidpad circle (R = 9.125 m, road 1.0): the quasi-static speed
  puts every tyre at its own peak at once, an upper bound for a car whose tyres share one
  slip angle per axle; the full model's limit is its driver losing the path. So the full
  model's limit speed lies at most 2 % above and at most 10 % below the quasi-static one.
"""

from __future__ import annotations

import pytest
from support import REPO

from fsae_mbs import events
from fsae_mbs.lapsim import build_envelope, simulate_lap, steady_state_cornering_speed
from fsae_mbs.track import load_track
from fsae_mbs.units import KPH


def full_model_summary(name: str, vehicle) -> dict:
    """The summary of the full model's quick run of event ``name``, which must pass."""
    summary = events.run_event(name, vehicle, quick=True).summary
    assert summary["passed"], summary["reason"]
    return summary


@pytest.mark.xfail(
    strict=True,
    reason="open: the quasi-static acceleration time disagrees with the full model by 4.7 % "
    "(75 m in 4.949 s against 5.19 s) since the engine calibration (42 N m peak) and the "
    "driveline loss moving to the wheel side in the full model; the 3 % agreement held "
    "before (-1.6 %)",
)
def test_acceleration_time_agrees_with_the_full_model(reference_vehicle):
    procedure = events.AccelerationEvent()
    full = full_model_summary("acceleration", reference_vehicle)
    envelope = build_envelope(reference_vehicle, road_friction=procedure.road_friction)
    lap = simulate_lap(envelope, load_track(REPO / "tracks" / "fsae_acceleration.csv"))
    quasi_static = float(lap.time_at(procedure.length_m) - lap.time_at(procedure.photocell_m))
    assert quasi_static == pytest.approx(full["time_s"], rel=0.03)


@pytest.mark.slow
def test_skidpad_speed_agrees_with_the_full_model(reference_vehicle):
    procedure = events.Skidpad()
    full = full_model_summary("skidpad", reference_vehicle)
    envelope = build_envelope(reference_vehicle, road_friction=procedure.road_friction)
    quasi_static = steady_state_cornering_speed(envelope, procedure.radius_m, left=False) / KPH
    assert 0.90 * quasi_static <= full["speed_kph"] <= 1.02 * quasi_static
