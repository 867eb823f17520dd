"""The events, found through entry points: the package's twelve and any plug-in's.

Every event is an entry point of group ``fsae_mbs.events`` (:data:`fsae_mbs.plugins.EVENTS`)
whose value is a module declaring ``EVENT``, an
:class:`~fsae_mbs.events.definition.EventDefinition`; fsae_mbs registers its own in its
``pyproject.toml``, a team's package the same way (docs/event_files.md, Your own event
package). An event's ``suite`` says whether it is an FSAE test (``fsae-mbs events`` runs
those, by their ``order``) or a manoeuvre (run one by one, and by studies as objectives);
its ``inputs`` say which figures of an earlier event it takes (the Ackermann test gives
tau_s to the step-steer series).

Cheap to import (the CLI's choices come from here): the names come from package metadata;
an event's module loads when its definition is first asked for (its title, suite, order,
a run). :data:`NAMES` is every name, sorted; :data:`FSAE_NAMES` and
:data:`MANOEUVRE_NAMES`, in run order, load the definitions.
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from types import ModuleType

from fsae_mbs.errors import InputError
from fsae_mbs.events.definition import EventDefinition
from fsae_mbs.events.progress import EventDone
from fsae_mbs.events.runner import quiet
from fsae_mbs.plugins import EVENTS as REGISTERED


@dataclass(frozen=True)
class EventEntry:
    """One registered event: its name and the module that declares it (the entry point's
    value; ``module:NAME`` names a declaration other than ``EVENT``)."""

    name: str
    module: str

    def load(self) -> ModuleType:
        """The event's module (imported on first use)."""
        return importlib.import_module(self.module.partition(":")[0])

    @property
    def definition(self):
        """The module's ``EVENT`` (:class:`~fsae_mbs.events.definition.EventDefinition`)."""
        return _definition(self)

    @property
    def title(self) -> str:
        return self.definition.title

    @property
    def suite(self) -> str:
        return self.definition.suite

    @property
    def order(self) -> int:
        return self.definition.order

    @property
    def inputs(self) -> tuple:
        return self.definition.inputs


@cache
def _definition(entry: EventEntry):
    """The checked ``EVENT`` of an entry's module (its name is the entry point's)."""
    if entry.name in REGISTERED:
        REGISTERED.entry_point(entry.name)  # refuses a name two packages declare
    attribute = entry.module.partition(":")[2] or "EVENT"
    declared = getattr(entry.load(), attribute, None)
    if not isinstance(declared, EventDefinition):
        raise InputError(
            f"entry point {entry.name} = {entry.module!r} names no module declaring "
            f"{attribute}, an EventDefinition", key=entry.name,
        )  # fmt: skip
    if declared.name != entry.name:
        raise InputError(
            f"entry point {entry.name!r} names a module whose EVENT is {declared.name!r}",
            key=entry.name,
        )
    return declared


#: Every registered event, by name (package metadata: no event module loads).
EVENTS = tuple(EventEntry(name, value) for name, value in sorted(REGISTERED.declared().items()))
#: Every event's name, sorted (the CLI's choices).
NAMES = tuple(entry.name for entry in EVENTS)


def entry(name: str) -> EventEntry:
    """The registry entry of event ``name``.

    Raises
    ------
    InputError
        For a name nobody registered (naming the registered ones).
    """
    for candidate in EVENTS:
        if candidate.name == name:
            return candidate
    # raises for a name nobody registered; else one registered since (plugins.refresh())
    return EventEntry(name, REGISTERED.entry_point(name).value)


def definition(name: str):
    """The :class:`~fsae_mbs.events.definition.EventDefinition` of event ``name``."""
    return entry(name).definition


def in_run_order(suite: str) -> tuple[EventEntry, ...]:
    """The events of ``suite`` by their declared order (ties: by name)."""
    return tuple(sorted((e for e in EVENTS if e.suite == suite), key=lambda e: e.order))


def __getattr__(name: str):
    """:data:`FSAE_NAMES` and :data:`MANOEUVRE_NAMES`, which load every definition."""
    suites = {"FSAE_NAMES": "fsae", "MANOEUVRE_NAMES": "manoeuvre"}
    if name not in suites:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return tuple(event.name for event in in_run_order(suites[name]))


def run_event(name: str, vehicle, **options):
    """Run one event by its name; ``options`` go to its definition's ``run``
    (``procedure``, ``quick``, ``backend``, ``progress`` and the event's own, such as the
    step-steer series' ``tau_s``). Returns its :class:`~fsae_mbs.result.Outcome`."""
    return definition(name).run(vehicle, **options)


def run_all(
    vehicle,
    *,
    quick=False,
    backend=None,
    progress: Callable[[str], None] | None = None,
    on_outcome: Callable[[str, object], None] | None = None,
) -> dict:
    """Every FSAE test (:data:`FSAE_NAMES`) in run order, each given its inputs from the
    earlier ones.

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
    progress = progress or quiet
    outcomes: dict = {}
    events = in_run_order("fsae")
    for number, event in enumerate(events, 1):
        options = dict(quick=quick, backend=backend, progress=progress)
        for needed in event.inputs:
            if needed.event in outcomes:
                options[needed.option] = outcomes[needed.event].summary.get(needed.key)
        started = time.perf_counter()
        progress(f"[{number}/{len(events)}] {event.name} ...")
        outcome = event.definition.run(vehicle, **options)
        outcomes[event.name] = outcome
        wall = time.perf_counter() - started
        text = f"[{number}/{len(events)}] {event.name}: {outcome.status.value} ({wall:.0f} s wall)"
        progress(EventDone(text, outcome.status))
        if on_outcome is not None:
            on_outcome(event.name, outcome)
    return outcomes
