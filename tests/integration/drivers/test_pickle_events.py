"""Events pickle (a process-pool or Dask worker receives them by pickle): every built-in
event, an event read from a file and a road with parameters come back equal, with the same
data hash, and an unpickled event plays exactly as the original on the test plant."""

from __future__ import annotations

import dataclasses
import pickle
from pathlib import Path

import numpy as np
import pytest
from plant import Plant, simulate

from fsae_mbs.drivers import MiniEventDriver, Road
from fsae_mbs.drivers.event_file import load_event
from fsae_mbs.events import (
    AccelerationEvent,
    AckermannTest,
    BrakeTest,
    Skidpad,
    StepSteerSeries,
    TiltTest,
)
from fsae_mbs.result import data_hash

DATA = Path(__file__).parent / "data"


def _round_trip(value):
    return pickle.loads(pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL))


def _events(vehicle):
    procedures = (TiltTest(), BrakeTest(), AccelerationEvent(), Skidpad(), AckermannTest(),
                  StepSteerSeries())  # fmt: skip
    for procedure in procedures:
        name = type(procedure).__name__
        if isinstance(procedure, Skidpad):
            yield name, procedure.event(vehicle, 12.0)  # entry speed, m/s
        else:
            yield name, procedure.event(vehicle)
    yield "file", load_event(DATA / "brake_test.toml", vehicle)


def test_every_event_round_trips_equal_with_the_same_hash(reference_vehicle):
    for name, event in _events(reference_vehicle):
        copy = _round_trip(event)
        assert copy == event, name
        assert data_hash(copy) == data_hash(event), name
        assert data_hash(event) == data_hash(_round_trip(copy)), name


def test_an_unpickled_event_plays_like_the_original(reference_vehicle):
    event = BrakeTest().event(reference_vehicle)
    logs = []
    for played in (event, _round_trip(event)):
        driver = MiniEventDriver(played)
        trace = simulate(Plant(), driver, 30.0)
        logs.append(([(r.name, r.end_time_s) for r in driver.log], trace["vx_m_per_s"]))
    assert logs[0][0] == logs[1][0]
    np.testing.assert_array_equal(logs[0][1], logs[1][1])


def test_road_parameters_pickle_and_stay_read_only():
    road = Road("tilt", 0.75, {"rate_rad_per_s": 0.01, "max_angle_rad": 1.0})
    assert _round_trip(road) == road
    with pytest.raises(TypeError):
        road.parameters["rate_rad_per_s"] = 0.02
    with pytest.raises(dataclasses.FrozenInstanceError):
        road.kind = "flat"


def test_events_differ_when_their_paths_differ(reference_vehicle):
    small, large = (
        Skidpad().event(reference_vehicle, 10.0),
        Skidpad(inner_diameter_m=16.0).event(reference_vehicle, 10.0),
    )
    assert small != large and data_hash(small) != data_hash(large)
