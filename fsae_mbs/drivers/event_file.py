"""Read a user's event from a TOML file (see ``docs`` in :func:`load_event`).

Units are in the key names (``steering_wheel_deg``, ``initial_speed_kph``, ``duration_s``);
everything returned is SI. A number may be given as the name of a vehicle attribute,
``"vehicle.powertrain.launch_speed_rpm"``, resolved against the car passed in. Every
failure is an :class:`~fsae_mbs.errors.InputError` naming the file and the key.
"""

from __future__ import annotations

import math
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
from fsae_mbs.drivers.mini_event import ROAD_KINDS, Event, MiniEvent, Road
from fsae_mbs.drivers.path import Path, Segment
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
ABORTS = {
    "spin": (SpinAbort, ("max_side_slip_deg", "min_speed_m_per_s", "hold_s")),
    "left_path": (LeftPathAbort, ("max_offset_m", "hold_s")),
    "wheel_lift": (WheelLiftAbort, ("min_normal_force_n", "hold_s")),
    "steering_lock": (SteeringLockAbort, ("limit_deg", "lock_deg")),
    "signal": (SignalAbort, ("signal", "test", "value", "why", "hold_s")),
}
TEXT_ABORT_FIELDS = ("signal", "test", "why")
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


def load_event(path: str | FilePath, vehicle=None) -> Event:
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
    """
    file = FilePath(path)
    data = Table.read(file, reference=_VehicleReference(vehicle))
    data.known("schema_version", "name", "description", "initial_speed_kph", "initial_gear",
               "road", "path", "aborts", "mini_events", *RUN_OPTIONS)  # fmt: skip
    if data.integer("schema_version", default=1) != 1:
        data.fail("schema_version", "only schema_version = 1 is understood")
    minis = data.tables("mini_events", default=[])
    if not minis:
        data.fail("mini_events", "needs one or more [[mini_events]]")
    try:
        return Event(
            name=data.string("name"),
            description=data.string("description", default=""),
            mini_events=tuple(_mini_event(table) for table in minis),
            aborts=tuple(_abort(table) for table in data.tables("aborts", default=[])),
            path=_path(data.table("path"), file.parent) if "path" in data else None,
            initial_speed_m_per_s=data.number("initial_speed_kph", default=0.0) * KPH,
            initial_gear=data.integer("initial_gear", default=1),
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


def _control(table: Table, factor: float):
    """A channel control; ``factor`` converts the channel's file unit to SI."""
    cls, fields = CONTROL_FIELDS[table.string("kind", choices=CONTROL_FIELDS)]
    table.known("kind", *fields)
    values = {}
    for name, scaled in fields.items():
        if name == "relative":
            if name in table:
                values[name] = table.boolean(name)
        elif name == "target_speed_kph":
            if name in table:
                values["target_speed_m_per_s"] = table.number(name) * KPH
        elif name in table or name in REQUIRED_CONTROL_FIELDS:
            values[name] = table.number(name) * (factor if scaled else 1.0)
    return cls(**values)


def _condition(table: Table) -> EndCondition:
    table.known("signal", "test", "value", "tolerance", "hold_s", "group")
    return EndCondition(
        table.string("signal"), table.string("test", choices=TESTS),
        table.number("value", default=0.0), table.number("tolerance", default=0.0),
        table.number("hold_s", default=0.0), table.string("group", default=""),
    )  # fmt: skip


def _mini_event(table: Table) -> MiniEvent:
    table.known("name", "end", "max_duration_s", *CHANNEL_KEYS)
    ends = table.tables("end", default=[])
    if not ends:
        table.fail("end", "needs a list of one or more end conditions")
    controls = {
        field: _control(table.table(key), factor)
        for key, (field, factor) in CHANNEL_KEYS.items()
        if key in table
    }
    return MiniEvent(
        name=table.string("name"),
        end=tuple(_condition(end) for end in ends),
        max_duration_s=table.number("max_duration_s", default=120.0),
        **controls,
    )


def _abort(table: Table):
    cls, fields = ABORTS[table.string("kind", choices=ABORTS)]
    table.known("kind", *fields)
    values = {
        name: table.string(name) if name in TEXT_ABORT_FIELDS else table.number(name)
        for name in fields
        if name in table
    }
    try:
        return cls(**values)
    except TypeError as error:
        table.fail("", f"incomplete abort: {error}")


def _road(table: Table) -> Road:
    table.known("kind", "friction_scale", "parameters")
    kind = table.string("kind", default="flat", choices=ROAD_KINDS)
    parameters = {}
    if "parameters" in table:
        values = table.table("parameters")
        parameters = {key: values.number(key) for key in values.keys()}
    return Road(kind, table.number("friction_scale", default=1.0), parameters)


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
