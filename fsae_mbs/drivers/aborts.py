"""Event-level aborts: conditions that end a whole event early, with the reason recorded.

Each abort looks at the :class:`~fsae_mbs.drivers.interface.VehicleState` (whose channels
the driver extends with ``path_offset_m``, ``path_s_m``, ``side_slip_rad``,
``side_slip_deg`` and ``path_heading_error_rad``) and returns a reason, or None. Frame
ISO 8855, SI units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from fsae_mbs.drivers.conditions import ConditionMonitor, EndCondition
from fsae_mbs.drivers.interface import VehicleState
from fsae_mbs.vehicle import CORNER_CODES

#: A normal force this close to the limit counts as reaching it, N.
LIFT_MARGIN_N = 1e-6


class Abort:
    """Base of event-level aborts: end conditions (grouped as in a mini-event) and a reason."""

    def monitor(self) -> AbortMonitor:
        """A fresh tracker of this abort for one run."""
        return AbortMonitor(self)

    def conditions(self) -> list[EndCondition]:  # pragma: no cover - subclasses override
        raise NotImplementedError

    def reason(self, state: VehicleState) -> str:  # pragma: no cover
        raise NotImplementedError


class AbortMonitor:
    """Tracks one abort over a run; ``check(state)`` returns the reason once it trips."""

    def __init__(self, abort: Abort):
        self.abort = abort
        self._monitor: ConditionMonitor | None = None

    def check(self, state: VehicleState) -> str | None:
        if self._monitor is None:
            self._monitor = ConditionMonitor(
                self.abort.conditions(), state.time_s, state.distance_m
            )
        if self._monitor.update(state) is not None:
            return self.abort.reason(state)
        return None


@dataclass(frozen=True)
class SpinAbort(Abort):
    """The car spins: side-slip beyond ``max_side_slip_deg`` above ``min_speed_m_per_s``."""

    max_side_slip_deg: float = 25.0
    min_speed_m_per_s: float = 2.0
    hold_s: float = 0.05

    def conditions(self) -> list[EndCondition]:
        """Side-slip beyond the limit either way (a group each), held, with the speed."""
        limit, hold, speed = self.max_side_slip_deg, self.hold_s, self.min_speed_m_per_s
        return [
            EndCondition("side_slip_deg", ">", limit, hold_s=hold, group="spin+"),
            EndCondition("speed_m_per_s", ">", speed, group="spin+"),
            EndCondition("side_slip_deg", "<", -limit, hold_s=hold, group="spin-"),
            EndCondition("speed_m_per_s", ">", speed, group="spin-"),
        ]

    def reason(self, state: VehicleState) -> str:
        slip = math.degrees(state.channels.get("side_slip_rad", 0.0))
        return f"spin: side-slip {slip:.1f} deg exceeds {self.max_side_slip_deg:g} deg"


@dataclass(frozen=True)
class LeftPathAbort(Abort):
    """The car leaves the road: more than ``max_offset_m`` from the driving line."""

    max_offset_m: float = 1.5
    hold_s: float = 0.0

    def conditions(self) -> list[EndCondition]:
        return [EndCondition("abs_path_offset_m", ">", self.max_offset_m, hold_s=self.hold_s)]

    def reason(self, state: VehicleState) -> str:
        offset = state.channels.get("path_offset_m", float("nan"))
        return (
            f"left the road: {offset:+.2f} m from the path "
            f"(limit {self.max_offset_m:g} m) at s = {state.channels.get('path_s_m', 0.0):.1f} m"
        )


@dataclass(frozen=True)
class WheelLiftAbort(Abort):
    """A wheel lifts: a normal force below ``min_normal_force_n`` (channels ``fz_<corner>_n``)."""

    min_normal_force_n: float = 0.0
    hold_s: float = 0.0

    def conditions(self) -> list[EndCondition]:
        return [
            EndCondition(
                f"fz_{code}_n", "<", self.min_normal_force_n + LIFT_MARGIN_N, hold_s=self.hold_s
            )
            for code in CORNER_CODES.values()
        ]

    def reason(self, state: VehicleState) -> str:
        loads = {code: state.channels.get(f"fz_{code}_n") for code in CORNER_CODES.values()}
        limit = self.min_normal_force_n + LIFT_MARGIN_N
        lifted = [code for code, fz in loads.items() if fz is not None and fz < limit]
        text = ", ".join(f"{code} {loads[code]:.1f} N" for code in lifted)
        return f"wheel lift: {text} (limit {self.min_normal_force_n:g} N)"


@dataclass(frozen=True)
class SignalAbort(Abort):
    """Any signal crossing a threshold: ``signal test value`` held ``hold_s``."""

    signal: str
    test: str
    value: float
    why: str
    hold_s: float = 0.0

    def conditions(self) -> list[EndCondition]:
        return [EndCondition(self.signal, self.test, self.value, hold_s=self.hold_s)]

    def reason(self, state: VehicleState) -> str:
        return f"{self.why}: {self.signal} {self.test} {self.value:g}"


@dataclass(frozen=True)
class SteeringLockAbort(Abort):
    """The steering wound to (nearly) full lock: the steering-wheel angle beyond
    ``limit_deg`` either way (terminal understeer: the line is lost).

    Attributes
    ----------
    limit_deg : float
        Largest steering-wheel angle allowed, deg.
    lock_deg : float
        The car's full lock, deg (for the reason).
    """

    limit_deg: float
    lock_deg: float

    def conditions(self) -> list[EndCondition]:
        return [
            EndCondition("steering_wheel_deg", ">", self.limit_deg),
            EndCondition("steering_wheel_deg", "<", -self.limit_deg),
        ]

    def reason(self, state: VehicleState) -> str:
        steer = abs(math.degrees(state.inputs.steering_wheel_rad))
        return f"understeer: steering wheel at {steer:.0f} deg of {self.lock_deg:.0f} deg lock"
