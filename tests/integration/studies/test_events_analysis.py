"""A study case of several events runs each and names its metrics by event."""

from __future__ import annotations

import pytest
from support import REFERENCE_CAR

from fsae_mbs import load_vehicle
from fsae_mbs.events.registry import run_event
from fsae_mbs.result import Status
from fsae_mbs.studies.analyses import AnalysisSpec, run_analysis


@pytest.mark.slow  # a study case of several events on the full model
def test_each_events_metrics_come_through_under_its_name():
    car = load_vehicle(REFERENCE_CAR).on_road(0.75)
    spec = AnalysisSpec("events", events=("j-turn", "brake-in-turn"), quick=True)
    together = run_analysis(spec, car)
    alone = run_event("j-turn", car, quick=True)
    assert together.status is Status.PASSED and together.metrics["passed"] == 1.0
    assert "brake-in-turn.min_fz_rl_n" in together.metrics
    for key, value in alone.metrics.items():  # the same run: the same figures
        if key != "wall_time_s":
            assert together.metrics[f"j-turn.{key}"] == value, key
