"""The recorded metric names (fsae_mbs/studies/metric_names.json) hold every metric the
analyses give, so that a study file's check never refuses a real one: fresh outcomes of
every registered event (quick, on the tests' bicycle plant: the same analysis code as
the full model), of the quasi-static lap, and the optimal control's solve figures.
Re-record with ``python -m fsae_mbs.studies.metric_names`` when this fails."""

from __future__ import annotations

import pytest
from plant_backend import PlantBackend
from support import REFERENCE_CAR, REPO

from fsae_mbs import load_track, load_vehicle
from fsae_mbs.events.registry import run_event
from fsae_mbs.lapsim import run_lap
from fsae_mbs.ocp.run import SOLVE_KEYS
from fsae_mbs.studies.analyses import AnalysisSpec, event_names
from fsae_mbs.studies.metric_names import metric_names


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(REFERENCE_CAR)


@pytest.mark.slow  # every registered event on the plant
@pytest.mark.parametrize("event", event_names())
def test_every_metric_of_an_event_is_known(vehicle, event):
    names = metric_names(AnalysisSpec("event", event=event, quick=True))
    assert names is not None, f"{event} is not in the catalogue: re-record it"
    outcome = run_event(event, vehicle, quick=True, backend=PlantBackend())
    unknown = [metric for metric in outcome.metrics if not names.has_metric(metric)]
    assert not unknown, f"{event} gives metrics the catalogue lacks: {unknown}"


def test_every_metric_of_the_lap_and_the_ocp_solve_is_known(vehicle):
    track = load_track(REPO / "tracks" / "fsae_skidpad.csv", step_m=1.0)
    spec = AnalysisSpec("lap", track=REPO / "tracks" / "fsae_skidpad.csv")
    names = metric_names(spec)
    assert all(names.has_metric(metric) for metric in run_lap(vehicle, track).metrics)
    ocp = metric_names(AnalysisSpec("ocp", track=spec.track))
    assert all(ocp.has_metric(key) for key in SOLVE_KEYS)
