"""The registry is the one list of events (the CLI offers exactly its names, lists them in
run order, and every entry's module declares the event's parts); an event's Outcome
survives pickling (studies send it between processes) and ``save`` writes the files the
CLI promises."""

import dataclasses
import json
import pickle
import re
import sys
from pathlib import Path

import pytest
from support import REFERENCE_CAR

from fsae_mbs import load_vehicle
from fsae_mbs.cli import build_parser
from fsae_mbs.errors import InputError
from fsae_mbs.events import registry
from fsae_mbs.events.definition import LAST, EventDefinition, Input
from fsae_mbs.result import Outcome, Status

sys.path.insert(0, str(Path(__file__).parent))
from plant_backend import PlantBackend  # noqa: E402


def _subcommand(name: str):
    parser = build_parser()
    (commands,) = [a for a in parser._actions if a.dest == "command"]
    return commands.choices[name]


def test_cli_choices_are_the_registry_names_in_run_order():
    (name,) = [a for a in _subcommand("event")._actions if a.dest == "name"]
    assert name.type("skidpad") == "skidpad" and name.type("my_event.toml") == "my_event.toml"
    with pytest.raises(Exception, match="step-steer"):
        name.type("autocross")
    assert registry.FSAE_NAMES == ("tilt", "brake", "acceleration", "ackermann", "skidpad",
                                   "step-steer")  # fmt: skip
    assert registry.MANOEUVRE_NAMES == ("constant-radius", "lane-change", "j-turn", "power-on-off",
                                        "brake-in-turn", "kerb-strike")  # fmt: skip
    one = _subcommand("event").format_help()
    assert all(event in one for event in registry.NAMES) and "event_files.md" in one
    every = _subcommand("events").format_help()
    assert all(event in every for event in registry.FSAE_NAMES)


def test_event_help_cites_the_repository_docs_only():
    text = _subcommand("event").format_help()
    assert set(re.findall(r"[\w./]*\.md", text)) == {"docs/procedures.md", "docs/event_files.md"}


def test_every_entry_names_a_module_declaring_the_events_parts():
    run_order = [*registry.FSAE_NAMES, *registry.MANOEUVRE_NAMES]
    assert sorted(run_order) == sorted(registry.NAMES)
    for entry in registry.EVENTS:
        event = entry.load().EVENT
        assert isinstance(event, EventDefinition) and event.name == entry.name
        assert callable(event.analysis) and callable(event.key_figures) and callable(event.plots)
        procedure = event.procedure()
        assert callable(procedure.quick) and (event.drive or procedure.end_time_s > 0.0)
        earlier = run_order[: run_order.index(entry.name)]
        assert all(needed.event in earlier for needed in entry.inputs), entry
    # the package's own hold the orders below a plug-in's default one
    assert all(entry.order < LAST for entry in registry.EVENTS)


def test_a_bad_declaration_is_refused_naming_the_entry_point():
    with pytest.raises(InputError, match="names no module declaring EVENT"):
        _ = registry.EventEntry("autocross", "fsae_mbs.events.analysis").definition
    with pytest.raises(InputError, match="whose EVENT is 'tilt'"):
        _ = registry.EventEntry("brake", "fsae_mbs.events.tilt").definition
    tilt = registry.definition("tilt")
    with pytest.raises(InputError, match="suite"):
        dataclasses.replace(tilt, suite="autocross")
    with pytest.raises(InputError, match="not among its options"):
        dataclasses.replace(tilt, inputs=(Input("tau_s", "ackermann", "tau_s"),))
    with pytest.raises(TypeError, match="takes no option"):
        registry.run_event("tilt", None, tau_s=0.2)


def test_an_unknown_event_is_refused_naming_the_known_ones():
    with pytest.raises(Exception, match="skidpad"):
        registry.run_event("autocross", None)


@pytest.fixture(scope="module")
def outcome():
    return registry.run_event("ackermann", load_vehicle(REFERENCE_CAR), quick=True,
                              backend=PlantBackend())  # fmt: skip


def test_outcome_survives_pickling(outcome, tmp_path):
    copy = pickle.loads(pickle.dumps(outcome))
    assert isinstance(copy, Outcome) and copy.status is outcome.status is Status.PASSED
    assert copy.to_json() == outcome.to_json()
    assert copy.metrics == outcome.metrics and copy.metrics["tau_s"] == outcome.summary["tau_s"]
    assert set(copy.channels) == {"driver_trace", "result"}
    for stem, channels in outcome.channels.items():
        assert copy.channels[stem].channels == channels.channels
        assert (copy.channels[stem]["time_s"] == channels["time_s"]).all()
    # the plot writer travels too
    assert (tmp_path / "ackermann.png") in copy.save(tmp_path)


def test_save_writes_the_summary_channels_and_plots(outcome, tmp_path):
    files = outcome.save(tmp_path / "ackermann")
    folder = tmp_path / "ackermann"
    names = {path.name for path in files}
    # what `fsae-mbs event` says it wrote: plots, channels (result.csv) and summary.json
    assert {"summary.json", "result.csv", "driver_trace.csv", "ackermann.png"} <= names
    assert all(path.is_file() for path in files)
    written = json.loads((folder / "summary.json").read_text())
    assert written["status"] == "passed" and written["passed"] is True
    assert written["files"] == [str(path) for path in files]
    today = {"event", "vehicle", "setup", "quick", "road_friction", "passed", "reason",
             "simulated_time_s", "wall_time_s", "runs", "tau_s", "steering_wheel_deg"}  # fmt: skip
    assert today <= set(written)
    assert written["vehicle_hash"] == outcome.vehicle_hash != ""
