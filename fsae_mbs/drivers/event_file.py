"""Read a user's event from a TOML file (see ``docs`` in :func:`load_event`).

Units are in the key names (``steering_wheel_deg``, ``initial_speed_kph``, ``duration_s``);
everything returned is SI. A number may be given as the name of a vehicle attribute,
``"vehicle.powertrain.launch_speed_rpm"``, resolved against the car passed in.

Everything is checked here, before anything runs: keys, control kinds and their fields,
the levels of the pedals and the gear, the signals of end conditions and aborts (against
the model's channels when given), the road's parameters. Every failure is an
:class:`~fsae_mbs.errors.InputError` naming the file and the key's TOML path
(``mini_events[1].end[0].signal``), with the nearest known name.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable
from pathlib import Path as FilePath

from fsae_mbs.drivers.aborts import (
    LeftPathAbort,
    SignalAbort,
    SpinAbort,
    SteeringLockAbort,
    WheelLiftAbort,
)
from fsae_mbs.drivers.conditions import TESTS, EndCondition
from fsae_mbs.drivers.controls import Constant, Machine, Ramp, Step
from fsae_mbs.drivers.mini_event import ROAD_PARAMETERS, Event, MiniEvent, Road
from fsae_mbs.drivers.path import Path, Segment
from fsae_mbs.drivers.signals import RENAMED, signal_names, unknown_signal
from fsae_mbs.errors import InputError
from fsae_mbs.io.schema import Table
from fsae_mbs.units import KPH

#: File channel key -> (MiniEvent field, factor from file unit to SI).
CHANNEL_KEYS = {
    "steering_wheel_deg": ("steering", math.pi / 180.0),
    "throttle": ("throttle", 1.0),
    "brake": ("brake", 1.0),
    "clutch": ("clutch", 1.0),
    "gear": ("gear", 1.0),
}
CONTROL_FIELDS = {
    "constant": (Constant, {"value": True, "relative": False}),
    "step": (Step, {"target": True, "duration_s": False, "start_s": False, "relative": False}),
    "ramp": (Ramp, {"rate_per_s": True, "start_s": False, "value": True, "relative": False}),
    "machine": (Machine, {"target_speed_kph": False}),
}
REQUIRED_CONTROL_FIELDS = ("target", "rate_per_s")  #: of step and ramp
TIME_FIELDS = ("duration_s", "start_s")  #: of controls: not negative
PEDALS = ("throttle", "brake", "clutch")  #: their absolute levels lie in [0, 1]
GEAR_KINDS = ("constant", "machine")
ABORTS = {
    "spin": (SpinAbort, ("max_side_slip_deg", "min_speed_m_per_s", "hold_s")),
    "left_path": (LeftPathAbort, ("max_offset_m", "hold_s")),
    "wheel_lift": (WheelLiftAbort, ("min_normal_force_n", "hold_s")),
    "steering_lock": (SteeringLockAbort, ("limit_deg", "lock_deg")),
    "signal": (SignalAbort, ("signal", "test", "value", "why", "hold_s")),
}
#: Top-level keys that say how to run and analyse the event (not part of the Event).
RUN_OPTIONS = ("analysis", "end_time_s")


def run_options(path: str | FilePath) -> dict:
    """The file's run options: ``analysis`` (a registered event whose analysis reads the
    run, or ``"generic"``, the default) and ``end_time_s`` (how long the model may run, s;
    None: the sum of the mini-events' maximum durations)."""
    data = Table.read(FilePath(path))
    end = data.number("end_time_s", default=None) if "end_time_s" in data else None
    if end is not None and not end > 0.0:
        data.fail("end_time_s", "must be positive")
    return {"analysis": data.string("analysis", default="generic"), "end_time_s": end}


def load_event(path: str | FilePath, vehicle=None, channels: Iterable[str] | None = None) -> Event:
    """Read an event file.

    The file holds ``name``, optional ``description``, ``initial_speed_kph``,
    ``initial_gear``, a ``[road]`` table (``kind``, ``friction_scale`` and, for a tilt or
    kerb road, ``parameters = {...}`` with that road's fields), an optional
    ``[path]`` (``segments = [{straight_m = 50}, {arc_radius_m = -9.125, arc_angle_deg =
    360}]`` or ``file = "line.csv"`` with ``x_m,y_m`` columns), ``[[aborts]]`` (``kind`` =
    spin, left_path, wheel_lift, steering_lock or signal, with that abort's fields) and
    ``[[mini_events]]``: ``name``, ``end = [{signal, test, value, tolerance, hold_s,
    group}]``, ``max_duration_s``, and per channel (``steering_wheel_deg``, ``throttle``,
    ``brake``, ``clutch``, ``gear``) a control table ``{kind = "constant" | "step" |
    "ramp" | "machine", ...}`` with the fields of that control; omitted channels hold.
    The run options ``analysis`` and ``end_time_s`` are read by :func:`run_options`.

    Parameters
    ----------
    path : path-like
    vehicle : Vehicle, optional
        Resolves values written as ``"vehicle.<attribute>..."``.
    channels : iterable of str, optional
        The model's result channels, which signals may name beside the driver's own
        (:func:`~fsae_mbs.drivers.signals.signal_names`). None: a signal that is not the
        driver's is taken for a model channel (read, and checked, when the run starts).

    Raises
    ------
    InputError
        Naming the file and the TOML path of the first bad key.
    """
    file = FilePath(path)
    signals = None if channels is None else signal_names(channels)
    data = Table.read(file, reference=_VehicleReference(vehicle))
    data.known("schema_version", "name", "description", "initial_speed_kph", "initial_gear",
               "road", "path", "aborts", "mini_events", *RUN_OPTIONS)  # fmt: skip
    if data.integer("schema_version", default=1) != 1:
        data.fail("schema_version", "only schema_version = 1 is understood")
    minis = data.tables("mini_events", default=[])
    if not minis:
        data.fail("mini_events", "needs one or more [[mini_events]]")
    _unique_names(minis)
    try:
        return Event(
            name=data.string("name"),
            description=data.string("description", default=""),
            mini_events=tuple(_mini_event(table, signals) for table in minis),
            aborts=tuple(_abort(table, signals) for table in data.tables("aborts", default=[])),
            path=_path(data.table("path"), file.parent) if "path" in data else None,
            initial_speed_m_per_s=data.non_negative("initial_speed_kph", default=0.0) * KPH,
            initial_gear=data.integer("initial_gear", low=0, default=1),
            road=_road(data.table("road", optional=True)),
        )
    except InputError as error:
        if error.file is not None:
            raise
        raise InputError(error.problem, file=file, key=error.key) from None


class _VehicleReference:
    """Resolves ``"vehicle.<attribute>..."`` written where a number is expected."""

    def __init__(self, vehicle):
        self.vehicle = vehicle

    def __call__(self, text: str):
        if not text.startswith("vehicle."):
            return text  # not a reference: refused as "not a number"
        if self.vehicle is None:
            raise ValueError(f"'{text}' refers to a vehicle: load the event with one")
        value = self.vehicle
        for name in text.split(".")[1:]:
            if not hasattr(value, name):
                raise ValueError(f"the vehicle has no '{name}' (in '{text}')")
            value = getattr(value, name)
        return value


def _signal(table: Table, key: str, signals: tuple[str, ...] | None) -> str:
    """The signal named at ``key``: a known one (any but a renamed one when ``signals`` is
    None), else the InputError with the nearest names."""
    name = table.string(key)
    if name in RENAMED or (signals is not None and name not in signals):
        table.fail(key, unknown_signal(name, signals or signal_names()))
    return name


def _control(table: Table, channel: str, factor: float):
    """The control of the file's ``channel`` key; ``factor`` converts its unit to SI."""
    kinds = GEAR_KINDS if channel == "gear" else CONTROL_FIELDS
    cls, fields = CONTROL_FIELDS[table.string("kind", choices=kinds)]
    table.known("kind", *fields)
    values = {}
    for name, scaled in fields.items():
        if name == "relative":
            if name in table:
                values[name] = table.boolean(name)
        elif name == "target_speed_kph":
            if name in table:
                values["target_speed_m_per_s"] = table.non_negative(name) * KPH
        elif name in TIME_FIELDS:
            if name in table:
                values[name] = table.non_negative(name)
        elif name in table or name in REQUIRED_CONTROL_FIELDS:
            values[name] = table.number(name) * (factor if scaled else 1.0)
    control = cls(**values)
    _check_level(table, channel, control)
    return control


def _check_level(table: Table, channel: str, control) -> None:
    """A pedal's absolute level within [0, 1]; a gear a whole number (0 or more when
    absolute)."""
    key = {Constant: "value", Step: "target"}.get(type(control))
    if key is None:
        return
    level, relative = getattr(control, key), control.relative
    if channel in PEDALS and not relative and not 0.0 <= level <= 1.0:
        table.fail(key, f"{level:g} is not a {channel} level in [0, 1] (1: fully pressed)")
    if channel == "gear" and (level != round(level) or (level < 0.0 and not relative)):
        table.fail(key, f"{level:g} is not a gear (0 neutral, 1, 2, ...)")


def _condition(table: Table, signals: tuple[str, ...] | None) -> EndCondition:
    table.known("signal", "test", "value", "tolerance", "hold_s", "group")
    signal = _signal(table, "signal", signals)
    test = table.string("test", choices=TESTS)
    hold_s = table.non_negative("hold_s", default=0.0)
    if test == "steady" and hold_s <= 0.0:
        table.fail("hold_s", "a 'steady' test needs a positive hold_s window")
    return EndCondition(
        signal, test, table.number("value", default=0.0),
        table.non_negative("tolerance", default=0.0), hold_s,
        table.string("group", default=""),
    )  # fmt: skip


def _unique_names(minis: list[Table]) -> None:
    """Every mini-event named, each name once (an analysis finds its phases by name)."""
    seen = set()
    for table in minis:
        name = table.string("name")
        if name in seen:
            table.fail("name", f"a second mini-event named '{name}' (names must be unique)")
        seen.add(name)


def _mini_event(table: Table, signals: tuple[str, ...] | None) -> MiniEvent:
    table.known("name", "end", "max_duration_s", *CHANNEL_KEYS)
    ends = table.tables("end", default=[])
    if not ends:
        table.fail("end", "needs a list of one or more end conditions")
    controls = {
        field: _control(table.table(key), key, factor)
        for key, (field, factor) in CHANNEL_KEYS.items()
        if key in table
    }
    return MiniEvent(
        name=table.string("name"),
        end=tuple(_condition(end, signals) for end in ends),
        max_duration_s=table.positive("max_duration_s", default=120.0),
        **controls,
    )


def _abort(table: Table, signals: tuple[str, ...] | None):
    cls, fields = ABORTS[table.string("kind", choices=ABORTS)]
    table.known("kind", *fields)
    needed = {f.name for f in dataclasses.fields(cls) if f.default is dataclasses.MISSING}
    values = {}
    for name in fields:
        if name not in table and name not in needed:
            continue  # the abort's default
        if name == "signal":
            values[name] = _signal(table, name, signals)
        elif name == "test":
            values[name] = table.string(name, choices=TESTS)
        elif name == "why":
            values[name] = table.string(name)
        elif name == "hold_s":
            values[name] = table.non_negative(name)
        else:
            values[name] = table.number(name)
    if values.get("test") == "steady" and not values.get("hold_s", 0.0) > 0.0:
        table.fail("hold_s", "a 'steady' test needs a positive hold_s window")
    return cls(**values)


def _road(table: Table) -> Road:
    table.known("kind", "friction_scale", "parameters")
    kind = table.string("kind", default="flat", choices=ROAD_PARAMETERS)
    friction = table.number("friction_scale", 0.0, 2.0, default=1.0)
    if friction <= 0.0:
        table.fail("friction_scale", "must be in (0, 2]")
    parameters = {}
    if "parameters" in table:
        values = table.table("parameters")
        if not ROAD_PARAMETERS[kind]:
            table.fail("parameters", f"a {kind} road takes no parameters")
        values.known(*ROAD_PARAMETERS[kind])
        parameters = {key: values.number(key) for key in values.keys()}
    return Road(kind, friction, parameters)


def _path(table: Table, folder: FilePath) -> Path:
    table.known("segments", "file")
    if "file" in table:
        return Path.from_csv(table.file_path("file", folder))
    segments = table.tables("segments", default=[])
    if not segments:
        table.fail("segments", "needs a list of segments (or a file)")
    return Path.from_segments([_segment(segment) for segment in segments])


def _segment(table: Table) -> Segment:
    table.known("straight_m", "arc_radius_m", "arc_angle_deg")
    if "straight_m" in table:
        return Segment.straight(table.number("straight_m"))
    radius = table.number("arc_radius_m")
    return Segment.arc(radius, math.radians(table.number("arc_angle_deg")))
