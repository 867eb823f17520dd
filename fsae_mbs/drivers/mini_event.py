"""Events as data: a list of mini-events, each a control per channel and end conditions.

Shaped like Adams/Car's event builder. An :class:`Event` also carries what the run starts
from (speed, gear, road) and the event-level aborts. Nothing here runs a model: a
:class:`~fsae_mbs.drivers.driver.MiniEventDriver` plays the event. SI units, ISO 8855.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from fsae_mbs._frozen import FrozenMap
from fsae_mbs.drivers.aborts import Abort
from fsae_mbs.drivers.conditions import EndCondition
from fsae_mbs.drivers.controls import CHANNELS, Constant, Control, Machine, Ramp, Step
from fsae_mbs.drivers.path import Path
from fsae_mbs.errors import InputError

HOLD = Constant(0.0, relative=True)  #: keep the channel where it stands
#: Each road kind's parameters (the fields of the model's road: ``TiltingPlatform`` and
#: ``Kerb`` of :mod:`fsae_mbs.mbs.road`).
ROAD_PARAMETERS = {
    "flat": (),
    "tilt": ("rate_rad_per_s", "max_angle_rad", "axis_y_m", "start_time_s", "ramp_s"),
    "kerb": ("x_start_m", "length_m", "height_m", "y_min_m", "y_max_m", "edge_m"),
}
ROAD_KINDS = tuple(ROAD_PARAMETERS)


@dataclass(frozen=True)
class MiniEvent:
    """One step of an event.

    Attributes
    ----------
    name : str
    end : tuple of EndCondition
        The mini-event ends when any group of these holds (see ConditionMonitor).
    steering, throttle, brake, clutch, gear : Control
        Control of each channel; default: hold the value in force at the start.
        Steering in steering-wheel rad, pedals 0-1 (clutch 1 = disengaged), gear integer.
    max_duration_s : float
        A mini-event still running after this long aborts the event (it cannot complete).
    """

    name: str
    end: tuple[EndCondition, ...]
    steering: Control = HOLD
    throttle: Control = HOLD
    brake: Control = HOLD
    clutch: Control = HOLD
    gear: Control = HOLD
    max_duration_s: float = 120.0

    def __post_init__(self):
        object.__setattr__(self, "end", tuple(self.end))
        if not self.end:
            raise InputError("a mini-event needs at least one end condition", key=self.name)
        for channel in CHANNELS:
            control = getattr(self, channel)
            if not isinstance(control, Control):
                raise InputError(
                    f"{control!r} is not a channel control", key=f"{self.name}.{channel}"
                )
        if isinstance(self.gear, Step | Ramp):
            raise InputError("gear takes a Constant or Machine control", key=f"{self.name}.gear")
        if self.max_duration_s <= 0.0:
            raise InputError("max_duration_s must be positive", key=f"{self.name}.max_duration_s")

    @property
    def holds_controls(self) -> bool:
        """True when every channel holds the value in force at the start (none named)."""
        return all(getattr(self, channel) == HOLD for channel in CHANNELS)

    def control(self, channel: str) -> Control:
        """The control of ``channel`` (one of CHANNELS)."""
        return getattr(self, channel)


@dataclass(frozen=True)
class Road:
    """The road the event runs on.

    Attributes
    ----------
    kind : str
        ``"flat"``, ``"tilt"`` (a platform tilting about the x axis) or ``"kerb"``.
    friction_scale : float
        Road friction as a fraction of the tyre file's test surface.
    parameters : Mapping
        Kind-specific values with units in their names (for example tilt
        ``rate_rad_per_s`` and ``max_angle_rad``).
    """

    kind: str = "flat"
    friction_scale: float = 1.0
    parameters: Mapping[str, float] = field(default_factory=FrozenMap)

    def __post_init__(self):
        if self.kind not in ROAD_KINDS:
            raise InputError(
                f"road '{self.kind}' is not one of {', '.join(ROAD_KINDS)}", key="road"
            )
        if not 0.0 < self.friction_scale <= 2.0:
            raise InputError("friction_scale must be in (0, 2]", key="road.friction_scale")
        unknown = sorted(set(self.parameters) - set(ROAD_PARAMETERS[self.kind]))
        if unknown:
            own = ", ".join(ROAD_PARAMETERS[self.kind]) or "none"
            raise InputError(f"a {self.kind} road takes no {unknown} (its own: {own})",
                             key="road.parameters")  # fmt: skip
        object.__setattr__(self, "parameters", FrozenMap(self.parameters))


@dataclass(frozen=True)
class Event:
    """A whole manoeuvre: mini-events in order, start conditions, aborts, driving line.

    Attributes
    ----------
    name : str
    mini_events : tuple of MiniEvent
    aborts : tuple of Abort
        Checked at every driver step of every mini-event.
    path : Path, optional
        Driving line for machine steering and for the leave-the-road abort; default a
        straight line along the ground x axis from the start point.
    initial_speed_m_per_s : float
    initial_gear : int
    road : Road
    description : str
    """

    name: str
    mini_events: tuple[MiniEvent, ...]
    aborts: tuple[Abort, ...] = ()
    path: Path | None = None
    initial_speed_m_per_s: float = 0.0
    initial_gear: int = 1
    road: Road = Road()
    description: str = ""

    def __post_init__(self):
        object.__setattr__(self, "mini_events", tuple(self.mini_events))
        object.__setattr__(self, "aborts", tuple(self.aborts))
        if not self.mini_events:
            raise InputError("an event needs at least one mini-event", key=self.name)
        names = [mini.name for mini in self.mini_events]
        if len(set(names)) != len(names):
            raise InputError("mini-event names must be unique", key=self.name)
        if self.initial_speed_m_per_s < 0.0 or not math.isfinite(self.initial_speed_m_per_s):
            raise InputError("initial speed must be finite and >= 0", key="initial_speed_m_per_s")

    @property
    def needs_path_follower(self) -> bool:
        """True when any mini-event steers by machine control."""
        return any(isinstance(mini.steering, Machine) for mini in self.mini_events)

    def driving_line(self) -> Path:
        """The event's path, or a straight line along x from the start point."""
        if self.path is not None:
            return self.path
        return Path([0.0, 1.0e4], [0.0, 0.0], [0.0, 0.0], name="straight")
