"""Named signals a mini-event can test: driver quantities and any result channel.

Frame: ISO 8855 chassis axes (x forward, y left, z up); SI units, names carry their unit.
One name per quantity: the side-slip angle (ISO 8855) is ``side_slip_rad`` and
``side_slip_deg``, signed; the names it had before are in :data:`RENAMED` and refused
with the new one.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable
from functools import partial

from fsae_mbs.drivers.interface import VehicleState
from fsae_mbs.errors import InputError, did_you_mean
from fsae_mbs.units import KPH, G

#: Quantities derived from the vehicle state (beside every channel of ``state.channels``).
STATE_QUANTITIES: dict[str, Callable[[VehicleState], float]] = {
    "event_time_s": lambda s: s.time_s,
    "engine_speed_rpm": lambda s: s.engine_speed_rpm,
    "speed_m_per_s": lambda s: s.speed_m_per_s,
    "speed_kph": lambda s: s.speed_m_per_s / KPH,
    "vx_m_per_s": lambda s: s.vx_m_per_s,
    "vy_m_per_s": lambda s: s.vy_m_per_s,
    "yaw_rate_rad_per_s": lambda s: s.yaw_rate_rad_per_s,
    "yaw_rate_deg_per_s": lambda s: math.degrees(s.yaw_rate_rad_per_s),
    "steering_wheel_rad": lambda s: s.inputs.steering_wheel_rad,
    "steering_wheel_deg": lambda s: math.degrees(s.inputs.steering_wheel_rad),
    "throttle": lambda s: s.inputs.throttle,
    "brake": lambda s: s.inputs.brake,
    "clutch": lambda s: s.inputs.clutch,
    "ax_m_per_s2": lambda s: s.ax_m_per_s2,
    "ay_m_per_s2": lambda s: s.ay_m_per_s2,
    "long_acc_g": lambda s: s.ax_m_per_s2 / G,
    "lat_acc_g": lambda s: s.ay_m_per_s2 / G,
    "distance_m": lambda s: s.distance_m,
    "gear": lambda s: float(s.gear),
    "x_m": lambda s: s.x_m,
    "y_m": lambda s: s.y_m,
    "yaw_rad": lambda s: s.yaw_rad,
}
#: Quantities measured from the start of the current mini-event.
MINI_EVENT_QUANTITIES = ("time_s", "mini_event_distance_m")
#: Signals the driver adds to each state's channels (:mod:`fsae_mbs.drivers.driver`).
DRIVER_SIGNALS = (
    "path_s_m", "path_offset_m", "abs_path_offset_m", "path_heading_error_rad",
    "side_slip_rad", "side_slip_deg", "mini_event_index",
)  # fmt: skip
#: Names of earlier releases -> (the name now, what to know about it).
RENAMED = {
    "sideslip_deg": ("side_slip_deg", ""),
    "abs_side_slip_deg": ("side_slip_deg", "signed: for its size test > v and < -v"),
}


def signal_names(model_channels: Iterable[str] = ()) -> tuple[str, ...]:
    """Every name a signal may take, each once: the mini-event's, the state's, the
    driver's, then ``model_channels`` (the model's result channels)."""
    names = (*MINI_EVENT_QUANTITIES, *STATE_QUANTITIES, *DRIVER_SIGNALS, *model_channels)
    return tuple(dict.fromkeys(names))


def unknown_signal(name: str, known: Iterable[str]) -> str:
    """Why ``name`` is no signal: its new name (a name of an earlier release), else the
    nearest of ``known`` (difflib); then every known name, once."""
    known = tuple(dict.fromkeys(known))
    if name in RENAMED:
        new, note = RENAMED[name]
        hint = f"; did you mean '{new}'? ('{name}' is now '{new}'{', ' + note if note else ''})"
    else:
        hint = did_you_mean(name, known, n=2)  # a unit of two: yaw_rate_rad/deg_per_s
    return f"unknown signal '{name}'{hint} (known: {', '.join(known)})"


def signal_value(
    name: str, state: VehicleState, start_time_s: float = 0.0, start_distance_m: float = 0.0
) -> float:
    """Value of the signal ``name`` now.

    Parameters
    ----------
    name : str
        ``time_s`` (time since the mini-event start), ``mini_event_distance_m``, one of
        :data:`STATE_QUANTITIES` (these take precedence over a channel of the same name),
        or any channel name in ``state.channels``.
    state : VehicleState
    start_time_s, start_distance_m : float
        Time and distance at the start of the mini-event.

    Raises
    ------
    InputError
        For a name that is neither a known quantity nor a channel of the state.
    """
    return signal_reader(name, start_time_s, start_distance_m)(state)


def signal_reader(
    name: str, start_time_s: float = 0.0, start_distance_m: float = 0.0
) -> Callable[[VehicleState], float]:
    """:func:`signal_value` of ``name`` as a function of the state alone, the name looked
    up once (cheaper for a test at every driver step); it pickles.

    Parameters
    ----------
    name : str
    start_time_s, start_distance_m : float
        As for :func:`signal_value`.
    """
    if name == "time_s":
        return partial(_time_since, start_time_s)
    if name == "mini_event_distance_m":
        return partial(_distance_since, start_distance_m)
    if name in STATE_QUANTITIES:  # cheap, from the contract: before the model's channels
        return partial(_state_quantity, name)
    return partial(_channel, name)


def _time_since(start_time_s: float, state: VehicleState) -> float:
    return state.time_s - start_time_s


def _distance_since(start_distance_m: float, state: VehicleState) -> float:
    return state.distance_m - start_distance_m


def _state_quantity(name: str, state: VehicleState) -> float:
    return float(STATE_QUANTITIES[name](state))


def _channel(name: str, state: VehicleState) -> float:
    try:  # one look-up (``in`` costs as much as reading, on the model's lazy channels)
        return float(state.channels[name])
    except KeyError:
        pass
    known = signal_names(sorted(state.channels))
    raise InputError(unknown_signal(name, known), key=name)
