"""The one list of the FSAE events, in the order ``fsae-mbs events`` runs them.

Each entry names an event module of this package, which holds the event's procedure
(a frozen dataclass), ``run(vehicle, procedure=None, *, quick, backend, progress, ...)
-> Outcome``, ``key_figures(summary) -> str`` for the events table and its plot writer.
An entry's ``inputs`` say which figures of an earlier event it takes (the Ackermann test
gives tau_s to the step-steer series). An entry's ``suite`` says whether it is an FSAE test
(``fsae-mbs events`` runs those) or one of the extra manoeuvres (run one by one, and by
studies as objectives). Adding an event is one new module and one entry.

Cheap to import (the CLI's choices and help come from here): an event's module loads when
the event runs.
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable
from dataclasses import dataclass
from types import ModuleType

from fsae_mbs.errors import InputError


@dataclass(frozen=True)
class Input:
    """A run option of an event taken from an earlier event's summary."""

    option: str  #: keyword of the event's ``run``
    event: str  #: the earlier event
    key: str  #: the key of its summary


@dataclass(frozen=True)
class EventEntry:
    """One event: its CLI name, its module, a one-line description, its inputs and suite."""

    name: str
    module: str
    title: str
    inputs: tuple[Input, ...] = ()
    suite: str = "fsae"  #: "fsae" (run by ``run_all``) or "manoeuvre"

    def load(self) -> ModuleType:
        """The event's module (imported on first use)."""
        return importlib.import_module(self.module)


EVENTS = (
    EventEntry("tilt", "fsae_mbs.events.tilt", "tilt table: normal forces against platform angle"),
    EventEntry("brake", "fsae_mbs.events.brake", "brake test: wheel lock times, stopping distance"),
    EventEntry("acceleration", "fsae_mbs.events.acceleration", "75 m from a standing start"),
    EventEntry("ackermann", "fsae_mbs.events.ackermann", "steering ratio tau_s on R = 50 m"),
    EventEntry("skidpad", "fsae_mbs.events.skidpad", "limit speed and circle time"),
    EventEntry(
        "step-steer", "fsae_mbs.events.step_steer", "understeer gradient K_us at 50 km/h",
        inputs=(Input("tau_s", "ackermann", "tau_s"),),
    ),
    EventEntry(
        "constant-radius", "fsae_mbs.events.constant_radius",
        "understeer gradient K_us on R = 15 m, speed rising (ISO 4138)",
        inputs=(Input("tau_s", "ackermann", "tau_s"),), suite="manoeuvre",
    ),
    EventEntry("lane-change", "fsae_mbs.events.lane_change",
               "double lane change: peak yaw rate, side-slip, offset", suite="manoeuvre"),
    EventEntry("j-turn", "fsae_mbs.events.j_turn",
               "step steer: response times, overshoots, TB factor", suite="manoeuvre"),
    EventEntry("power-on-off", "fsae_mbs.events.power_on_off",
               "throttle on/off in a bend: yaw and path change", suite="manoeuvre"),
    EventEntry("brake-in-turn", "fsae_mbs.events.brake_in_turn",
               "braking in a bend: yaw change, rear wheel loads", suite="manoeuvre"),
    EventEntry("kerb-strike", "fsae_mbs.events.kerb_strike",
               "50 mm kerb in a bend: wheel loads, lift, yaw", suite="manoeuvre"),
)  # fmt: skip
#: Every event's name in registry order (the CLI's choices).
NAMES = tuple(entry.name for entry in EVENTS)
#: The FSAE tests, in the order ``run_all`` runs them.
FSAE_NAMES = tuple(entry.name for entry in EVENTS if entry.suite == "fsae")
#: The extra manoeuvres (docs/procedures.md, Extra manoeuvres).
MANOEUVRE_NAMES = tuple(entry.name for entry in EVENTS if entry.suite == "manoeuvre")


def entry(name: str) -> EventEntry:
    """The registry entry of event ``name``.

    Raises
    ------
    InputError
        For a name the registry does not hold (naming the known ones).
    """
    for candidate in EVENTS:
        if candidate.name == name:
            return candidate
    raise InputError(f"unknown event (known: {', '.join(NAMES)})", key=name)


def run_event(name: str, vehicle, **options):
    """Run one event by its name; ``options`` go to its module's ``run`` (``procedure``,
    ``quick``, ``backend``, ``progress`` and the event's own, such as the step-steer
    series' ``tau_s``). Returns its :class:`~fsae_mbs.result.Outcome`."""
    return entry(name).load().run(vehicle, **options)


def run_all(
    vehicle,
    *,
    quick=False,
    backend=None,
    progress: Callable[[str], None] | None = None,
    on_outcome: Callable[[str, object], None] | None = None,
) -> dict:
    """Every FSAE test (:data:`FSAE_NAMES`) in registry order, each given its inputs from
    the earlier ones.

    Parameters
    ----------
    progress : callable, optional
        Gets a line at each event's start and end (an :class:`EventDone` line, which
        carries the status), and the events' own progress lines.
    on_outcome : callable, optional
        ``on_outcome(name, outcome)`` as each event ends (the CLI saves it there, so that
        the files of finished events exist while the next one runs).

    Returns
    -------
    dict of str to Outcome
        By event name, in run order.
    """
    from fsae_mbs.events.progress import EventDone

    progress = progress or _quiet
    outcomes: dict = {}
    events = [event for event in EVENTS if event.suite == "fsae"]
    for number, event in enumerate(events, 1):
        options = dict(quick=quick, backend=backend, progress=progress)
        for needed in event.inputs:
            if needed.event in outcomes:
                options[needed.option] = outcomes[needed.event].summary.get(needed.key)
        started = time.perf_counter()
        progress(f"[{number}/{len(events)}] {event.name} ...")
        outcome = event.load().run(vehicle, **options)
        outcomes[event.name] = outcome
        wall = time.perf_counter() - started
        text = f"[{number}/{len(events)}] {event.name}: {outcome.status.value} ({wall:.0f} s wall)"
        progress(EventDone(text, outcome.status))
        if on_outcome is not None:
            on_outcome(event.name, outcome)
    return outcomes


def _quiet(message: str) -> None:
    pass
