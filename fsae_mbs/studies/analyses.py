"""The one adapter between the study engine and the analyses it runs.

A study runs one analysis per case: an FSAE event (full or quick), several events one
after another (``kind = "events"``: their metrics named ``"event.metric"``), the
quasi-static lap on a track, the minimum-lap-time optimal control on a track, or a Python
function named ``"module:function"`` (a user's own analysis). :func:`run_analysis` is the
only place that calls into them, and every call returns an
:class:`~fsae_mbs.result.Outcome`.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import importlib
import importlib.util
from dataclasses import dataclass, field
from pathlib import Path

from fsae_mbs.errors import require_extra
from fsae_mbs.events.registry import NAMES, run_event
from fsae_mbs.io.schema import Table
from fsae_mbs.ocp import OcpSettings, run_ocp
from fsae_mbs.result import Outcome, Status

KINDS = ("event", "events", "lap", "ocp", "function")
_SEVERITY = (Status.PASSED, Status.FAILED, Status.ERROR)
#: Keys of each kind's [analysis] table besides ``kind``.
KIND_KEYS = {
    "event": {"event", "quick"},
    "events": {"events", "quick"},
    "lap": {"track", "step_m"},
    "ocp": {"track", "step_m", "scheme", "max_iterations"},
    "function": {"function", "options"},
}


@dataclass(frozen=True)
class AnalysisSpec:
    """What one case runs; plain data, picklable, the same in every worker.

    Attributes
    ----------
    kind : str
        ``"event"``, ``"events"``, ``"lap"``, ``"ocp"`` or ``"function"``.
    event : str
        The registered event name (``kind = "event"``): ``"skidpad"``, ``"brake"``, ...
    events : tuple of str
        The registered events a case runs in turn (``kind = "events"``).
    quick : bool
        Run the events' quick variants.
    track : Path, optional
        The track CSV (lap and OCP).
    step_m : float
        Track resolution, m.
    scheme : str
        OCP transcription (``"trapezoidal"`` or ``"radau"``).
    max_iterations : int
        OCP solver iteration limit.
    function : str
        ``"module:function"`` or ``"/path/to/file.py:function"``, taking
        ``(vehicle, **options)`` and returning an Outcome.
    options : dict
        Keyword options of the function.
    """

    kind: str
    event: str = ""
    events: tuple[str, ...] = ()
    quick: bool = False
    track: Path | None = None
    step_m: float = 0.5
    scheme: str = "trapezoidal"
    max_iterations: int = 1000
    function: str = ""
    options: dict = field(default_factory=dict)

    @property
    def label(self) -> str:
        """A short name: ``"skidpad (quick)"``, ``"lap fsae_autocross"``."""
        if self.kind in ("event", "events"):
            names = self.event if self.kind == "event" else " + ".join(self.events)
            return names + (" (quick)" if self.quick else "")
        if self.kind in ("lap", "ocp"):
            return f"{self.kind} {self.track.stem}"
        return self.function

    def identity(self) -> dict:
        """What the case id hashes: the fields, with the track file's content hash."""
        data = {
            "kind": self.kind,
            "event": self.event,
            "quick": self.quick,
            **({"events": list(self.events)} if self.events else {}),
            "step_m": self.step_m,
            "scheme": self.scheme,
            "max_iterations": self.max_iterations,
            "function": self.function,
            "options": self.options,
        }
        if self.track is not None:
            data["track"] = hashlib.sha256(Path(self.track).read_bytes()).hexdigest()
        module = self.function.rpartition(":")[0]
        if module.endswith(".py"):
            data["function_file"] = hashlib.sha256(Path(module).read_bytes()).hexdigest()
        return data

    def to_dict(self) -> dict:
        """JSON-ready form (the store's ``study.json``)."""
        data = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        data["events"] = list(self.events)
        return {**data, "track": None if self.track is None else str(self.track)}


def analysis_from_table(table: dict, folder: Path, source: Path) -> AnalysisSpec:
    """Check the study file's ``[analysis]`` table and build the spec.

    Raises
    ------
    InputError
        For an unknown kind, an unknown event, an unknown key or a missing track.
    """
    analysis = Table(table, source, "analysis.")
    kind = analysis.string("kind", choices=KINDS)
    analysis.known("kind", *sorted(KIND_KEYS[kind]))
    quick = analysis.boolean("quick", default=False)
    if kind == "event":
        return AnalysisSpec("event", event=_event_name(analysis, "event"), quick=quick)
    if kind == "events":
        events = analysis.value("events")
        if not isinstance(events, list) or not events:
            analysis.fail("events", "give a list of event names")
        names = tuple(_event_name(analysis, f"events[{i}]", name) for i, name in enumerate(events))
        if len(set(names)) < len(names):
            analysis.fail("events", "an event is named twice")
        return AnalysisSpec("events", events=names, quick=quick)
    if kind == "function":
        name = analysis.string("function")
        if ":" not in name:
            analysis.fail("function", "give 'module:function' or 'file.py:function'")
        module, _, function = name.rpartition(":")
        if module.endswith(".py"):
            path = (folder / module).resolve()
            if not path.is_file():
                analysis.fail("function", f"{path} not found")
            name = f"{path}:{function}"
        options = analysis.table("options", optional=True).data
        return AnalysisSpec("function", function=name, options=dict(options))
    path = (folder / analysis.string("track")).resolve()
    if not path.is_file():
        analysis.fail("track", f"{path} not found")
    return AnalysisSpec(
        kind,
        track=path,
        step_m=analysis.positive("step_m", default=0.5 if kind == "lap" else 1.0),
        scheme=analysis.string("scheme", default="trapezoidal"),
        max_iterations=analysis.integer("max_iterations", low=1, default=1000),
    )


def _event_name(analysis: Table, key: str, name=None) -> str:
    """A registered event's name at ``key`` (``name``: its value, for list entries)."""
    name = analysis.value(key) if name is None else name
    if name not in event_names():
        analysis.fail(key, f"unknown event {name!r} (known: {', '.join(event_names())})")
    return name


def event_names() -> tuple[str, ...]:
    """The registered events."""
    return NAMES


def run_analysis(spec: AnalysisSpec, vehicle) -> Outcome:
    """Run the case's analysis on ``vehicle`` (its set-up in force); always an Outcome.

    Exceptions from the analysis propagate: the study's worker stores them as errors.
    """
    if spec.kind == "event":
        return _event(spec, vehicle)
    if spec.kind == "events":
        return _events(spec, vehicle)
    if spec.kind == "lap":
        return _lap(spec, vehicle)
    if spec.kind == "ocp":
        return _ocp(spec, vehicle)
    return _function(spec, vehicle)


def _event(spec: AnalysisSpec, vehicle) -> Outcome:
    return run_event(spec.event, vehicle, quick=spec.quick)


def _events(spec: AnalysisSpec, vehicle) -> Outcome:
    """The events in turn, as one Outcome: each event's metrics as ``"event.metric"``
    (``"j-turn.tb_factor_s_deg"``), ``passed`` when all passed; the worst status wins
    (an error over a fail over a pass) and the reasons of those not passed are joined."""
    outcomes = [run_event(name, vehicle, quick=spec.quick) for name in spec.events]
    named = list(zip(spec.events, outcomes, strict=True))
    summary = {f"{name}.{key}": value for name, o in named for key, value in o.metrics.items()}
    summary["passed"] = all(o.passed for o in outcomes)
    worst = max((o.status for o in outcomes), key=_SEVERITY.index)
    reason = "; ".join(f"{name}: {o.reason}" for name, o in named if not o.passed)
    return Outcome.for_vehicle(spec.label, vehicle, worst, reason or "all passed", summary=summary)


def _lap(spec: AnalysisSpec, vehicle) -> Outcome:
    from fsae_mbs.lapsim import run_lap  # lazy: scipy

    return run_lap(vehicle, _track(spec))


def _ocp(spec: AnalysisSpec, vehicle) -> Outcome:
    require_extra("casadi", "ocp")

    settings = OcpSettings(
        step_m=spec.step_m, scheme=spec.scheme, max_iterations=spec.max_iterations
    )
    return run_ocp(vehicle, _track(spec), settings=settings)


def _track(spec: AnalysisSpec):
    """The analysis's track, read once per process while its file is unchanged (a
    :class:`~fsae_mbs.track.Track` is frozen and read-only, so cases may share it)."""
    stat = Path(spec.track).stat()
    return _read_track(str(spec.track), spec.step_m, (stat.st_mtime_ns, stat.st_size))


@functools.lru_cache(maxsize=8)
def _read_track(path: str, step_m, stamp):
    from fsae_mbs.track import load_track  # lazy: scipy

    return load_track(path, step_m=step_m)


def _function(spec: AnalysisSpec, vehicle) -> Outcome:
    module_name, _, name = spec.function.rpartition(":")
    function = getattr(_module(module_name), name)
    outcome = function(vehicle, **spec.options)
    if not isinstance(outcome, Outcome):
        raise TypeError(f"{spec.function} returned {type(outcome).__name__}, not an Outcome")
    return outcome


def _module(name: str):
    """The module ``name``, or the Python file at that path."""
    if not name.endswith(".py"):
        return importlib.import_module(name)
    module_spec = importlib.util.spec_from_file_location(Path(name).stem, name)
    module = importlib.util.module_from_spec(module_spec)
    module_spec.loader.exec_module(module)
    return module
