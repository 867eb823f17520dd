"""Every event file shipped in events/ (docs/event_files.md) loads on the reference car and
plays to its end on the test plant through `fsae_mbs.events.user_event.run_file`, with the
analysis it names; the event files of the package's procedures play exactly as the
procedures' own events (same mini-events, ends, aborts, road, start) - they are copies a
user edits, so they must not drift."""

import dataclasses
import sys
from collections.abc import Mapping
from pathlib import Path

import pytest
from support import REFERENCE_CAR, REPO

from fsae_mbs import load_vehicle
from fsae_mbs.drivers import load_event
from fsae_mbs.drivers.event_file import run_options
from fsae_mbs.events import registry
from fsae_mbs.events.user_event import run_file
from fsae_mbs.result import Status

sys.path.insert(0, str(Path(__file__).parents[2]))
from plant_backend import PlantBackend  # noqa: E402


def flat(value) -> list:
    """Every field of a (nested) dataclass, tuple or mapping, in order: type names and
    texts as they are, numbers as floats."""
    if dataclasses.is_dataclass(value):
        return [type(value).__name__] + [x for f in dataclasses.fields(value)
                                         for x in flat(getattr(value, f.name))]  # fmt: skip
    if isinstance(value, tuple | list):
        return [x for item in value for x in flat(item)]
    if isinstance(value, Mapping):
        return [x for key in sorted(value) for x in (key, *flat(value[key]))]
    return [value if isinstance(value, str | None) else float(value)]


SHIPPED = sorted((REPO / "events").glob("*.toml"))


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(REFERENCE_CAR)


def test_every_event_and_manoeuvre_is_shipped_as_a_file():
    analyses = {run_options(file)["analysis"] for file in SHIPPED}
    assert set(registry.NAMES) - {"skidpad"} <= analyses  # skidpad: one run, generic
    assert len(SHIPPED) == len(registry.NAMES)


@pytest.mark.parametrize("file", SHIPPED, ids=lambda f: f.stem)
def test_shipped_file_plays_on_the_plant(file, vehicle):
    # the plant is a bicycle model with simple tyres: near the limit it may spin or leave
    # the lane (a failed verdict); an error or a mini-event that never ends is the file's
    outcome = run_file(file, vehicle, quick=True, backend=PlantBackend())
    assert outcome.status is not Status.ERROR, outcome.reason
    assert outcome.summary["runs"] == 1
    assert "did not end within" not in outcome.reason, outcome.reason
    assert outcome.metrics, "no figures"


@pytest.mark.parametrize("file", [f for f in SHIPPED if run_options(f)["analysis"] != "generic"],
                         ids=lambda f: f.stem)  # fmt: skip
def test_shipped_file_is_the_procedures_event(file, vehicle):
    name = run_options(file)["analysis"]
    module = registry.entry(name).load()
    procedure_class = next(
        value for value in vars(module).values()
        if isinstance(value, type) and hasattr(value, "quick") and hasattr(value, "event")
        and value.__module__ == module.__name__
    )  # fmt: skip
    own, from_file = procedure_class().event(vehicle), load_event(file, vehicle)
    for part in ("mini_events", "aborts", "road"):
        copy, original = flat(getattr(from_file, part)), flat(getattr(own, part))
        assert [x for x in copy if not isinstance(x, float)] == [
            x for x in original if not isinstance(x, float)
        ], part
        # a km/h file value comes back to m/s within a few ulp
        numbers = [x for x in copy if isinstance(x, float)]
        assert numbers == pytest.approx([x for x in original if isinstance(x, float)], rel=1e-12)
    assert from_file.initial_speed_m_per_s == pytest.approx(own.initial_speed_m_per_s)
    assert from_file.initial_gear == own.initial_gear
    if own.path is not None:
        line, copy = own.driving_line(), from_file.driving_line()
        assert copy.length_m == pytest.approx(line.length_m, abs=0.3)
        for s in (0.3, 0.6, 0.9):
            x, y = line.point_at(s * line.length_m)
            assert copy.project(x, y).lateral_offset_m == pytest.approx(0.0, abs=0.02)
