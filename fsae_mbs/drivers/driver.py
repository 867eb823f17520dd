"""The mini-event driver: plays an :class:`~fsae_mbs.drivers.mini_event.Event`.

It satisfies the :class:`~fsae_mbs.drivers.interface.Driver` protocol: each driver step it
checks the event-level aborts and the current mini-event's end conditions, moves to the
next mini-event when they hold, and evaluates every channel's control (open loop, or
machine control by the path follower, the speed controller and the up-shifter). It keeps
a light trace (path position, offset, inputs) and a log of mini-events and shifts.

Frame: ground axes of the run, ISO 8855; SI units (steering-wheel angle in rad).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from fsae_mbs.drivers.conditions import ConditionMonitor
from fsae_mbs.drivers.controls import Machine, clamp
from fsae_mbs.drivers.interface import DriverInputs, VehicleState
from fsae_mbs.drivers.mini_event import Event, MiniEvent
from fsae_mbs.drivers.path import Path, Projection
from fsae_mbs.drivers.path_follower import PathFollower, PathFollowerTuning
from fsae_mbs.drivers.shifting import ShiftPlan, UpShifter
from fsae_mbs.drivers.speed_controller import SpeedController, SpeedControllerTuning

#: What the driver records at each of its steps: the state it saw and the inputs it gave.
TRACE_KEYS = (
    "time_s", "x_m", "y_m", "yaw_rad", "vx_m_per_s", "vy_m_per_s", "speed_m_per_s",
    "yaw_rate_rad_per_s", "ax_m_per_s2", "ay_m_per_s2", "distance_m", "engine_speed_rpm",
    "side_slip_rad", "path_s_m", "path_offset_m", "steering_wheel_rad", "throttle", "brake",
    "clutch", "gear", "mini_event_index", "curvature_demand_per_m",
)  # fmt: skip


@dataclass(frozen=True)
class DriverTuning:
    """Tuning of all machine controllers."""

    path: PathFollowerTuning = field(default_factory=PathFollowerTuning)
    speed: SpeedControllerTuning = field(default_factory=SpeedControllerTuning)
    shift_gap_s: float = 0.3


@dataclass
class MiniEventRecord:
    """What happened in one mini-event (times in s, distance in m, speed in m/s)."""

    name: str
    start_time_s: float
    start_distance_m: float
    start_speed_m_per_s: float
    end_time_s: float | None = None
    end_reason: str | None = None


@dataclass(frozen=True)
class Outcome:
    """How the event ended: ``completed`` or not, with the reason and the time."""

    completed: bool
    reason: str
    time_s: float


class MiniEventDriver:
    """Driver that plays an event's mini-events in order.

    Parameters
    ----------
    event : Event
    path_follower : PathFollower, optional
        Needed when a mini-event steers by machine control.
    speed_controller : SpeedController, optional
        Used for machine throttle and brake (a default one when omitted).
    shifter : UpShifter, optional
        Needed when a mini-event shifts by machine control.
    top_gear : int
        Highest gear (inputs are clamped to 0 ... top_gear).
    steering_limit_rad : float
        Largest steering-wheel angle either way.
    """

    def __init__(
        self,
        event: Event,
        path_follower: PathFollower | None = None,
        speed_controller: SpeedController | None = None,
        shifter: UpShifter | None = None,
        top_gear: int = 6,
        steering_limit_rad: float = math.radians(120.0),
    ):
        if event.needs_path_follower and path_follower is None:
            raise ValueError(
                f"event '{event.name}' steers by machine control: give a path_follower"
            )
        needs_shifter = any(isinstance(m.gear, Machine) for m in event.mini_events)
        if needs_shifter and shifter is None:
            raise ValueError(f"event '{event.name}' shifts by machine control: give a shifter")
        self.event = event
        self.path_follower, self.shifter = path_follower, shifter
        self.speed_controller = speed_controller or SpeedController()
        self.top_gear, self.steering_limit_rad = top_gear, steering_limit_rad
        self.path: Path = path_follower.path if path_follower else event.driving_line()
        self.log: list[MiniEventRecord] = []
        self.outcome: Outcome | None = None
        self.trace: dict[str, list[float]] = {key: [] for key in TRACE_KEYS}
        self._trace_lists = [self.trace[key] for key in TRACE_KEYS]  # in the order of TRACE_KEYS
        self._aborts = [abort.monitor() for abort in event.aborts]
        self._index = -1
        self._monitor: ConditionMonitor | None = None
        self._initial: DriverInputs | None = None
        self._last: DriverInputs | None = None
        self._projection: Projection | None = None

    @classmethod
    def for_vehicle(cls, event: Event, vehicle, tuning: DriverTuning | None = None):
        """A driver with machine controllers set from ``vehicle``'s data.

        Parameters
        ----------
        event : Event
        vehicle : fsae_mbs.vehicle.Vehicle
        tuning : DriverTuning, optional
        """
        tuning = tuning or DriverTuning()
        powertrain = vehicle.powertrain
        follower = PathFollower(
            event.driving_line(),
            vehicle.wheelbase_m,
            steering_ratio_estimate(vehicle),
            vehicle.steering.steering_wheel_limit_rad,
            tuning.path,
        )
        plan = ShiftPlan(
            powertrain.upshift_speed_rpm,
            powertrain.shift_time_s,
            len(powertrain.gear_ratios),
            min_gap_s=tuning.shift_gap_s,
        )
        return cls(
            event,
            path_follower=follower,
            speed_controller=SpeedController(tuning.speed),
            shifter=UpShifter(plan),
            top_gear=len(powertrain.gear_ratios),
            steering_limit_rad=vehicle.steering.steering_wheel_limit_rad,
        )

    # -- the Driver protocol ------------------------------------------------------------

    def synchronize(self, state: VehicleState) -> DriverInputs:
        """Inputs to apply from ``state.time_s`` until the next call."""
        if self.outcome is not None:
            return self._last or state.inputs
        state = self._with_driver_signals(state)
        if self._index < 0:
            self._start(0, state, state.inputs)
        reason = self._abort_reason(state)
        if reason is not None:
            self._finish(False, reason, state)
            return self._last
        ended = self._monitor.update(state)
        mini = self.current
        if ended is not None:
            self._close(state, f"{ended.signal} {ended.test} {ended.value:g}")
            if self._index + 1 >= len(self.event.mini_events):
                self._finish(True, f"completed: {mini.name} ended on {ended.signal}", state)
                return self._last
            self._start(self._index + 1, state, self._last or state.inputs)
        elif state.time_s - self.log[-1].start_time_s > mini.max_duration_s:
            self._finish(False, _timed_out(mini), state)
            return self._last
        self._last = self._evaluate(state)
        self._record(state, self._last)
        return self._last

    def trace_arrays(self) -> dict[str, np.ndarray]:
        """The trace as arrays (one sample per driver step)."""
        return {key: np.asarray(values, dtype=float) for key, values in self.trace.items()}

    def finished(self) -> str | None:
        """The reason the event ended (completed or aborted), or None while it runs."""
        return None if self.outcome is None else self.outcome.reason

    # -- internals ----------------------------------------------------------------------

    @property
    def current(self) -> MiniEvent:
        """The mini-event being played."""
        return self.event.mini_events[max(self._index, 0)]

    @property
    def shift_times_s(self) -> list[float]:
        """Start times of the automatic up-shifts so far, s."""
        return [] if self.shifter is None else list(self.shifter.shift_times_s)

    def _abort_reason(self, state: VehicleState) -> str | None:
        """The reason of the first event-level abort that trips now, else None."""
        for abort in self._aborts:
            reason = abort.check(state)
            if reason:
                return reason
        return None

    def _start(self, index: int, state: VehicleState, inputs: DriverInputs) -> None:
        self._index = index
        mini = self.event.mini_events[index]
        self._initial = inputs
        self._monitor = ConditionMonitor(mini.end, state.time_s, state.distance_m)
        self.log.append(
            MiniEventRecord(mini.name, state.time_s, state.distance_m, state.speed_m_per_s)
        )
        speed_controls = [c for c in (mini.throttle, mini.brake) if isinstance(c, Machine)]
        if _crawl(mini):
            speed_controls.append(mini.clutch)
        if speed_controls:
            control = speed_controls[0]
            target = control.target_speed_m_per_s
            target = state.speed_m_per_s if target is None else target
            self.speed_controller.start(target, inputs.throttle, inputs.brake, state.speed_m_per_s)
        if self.path_follower is not None and isinstance(mini.steering, Machine):
            self.path_follower.reset(inputs.steering_wheel_rad)

    def _close(self, state: VehicleState, reason: str) -> None:
        self.log[-1].end_time_s, self.log[-1].end_reason = state.time_s, reason

    def _finish(self, completed: bool, reason: str, state: VehicleState) -> None:
        if self.log and self.log[-1].end_time_s is None:
            self._close(state, reason)
        self.outcome = Outcome(completed, reason, state.time_s)
        if self._last is None:
            self._last = state.inputs
        self._record(state, self._last)  # the final state closes the trace

    def _evaluate(self, state: VehicleState) -> DriverInputs:
        mini, initial = self.current, self._initial
        elapsed = state.time_s - self.log[-1].start_time_s
        if isinstance(mini.steering, Machine):
            steering = self.path_follower.steer(state, self._projection)
        else:
            steering = mini.steering.evaluate(elapsed, initial.steering_wheel_rad)
        throttle = _open_loop(mini.throttle, elapsed, initial.throttle)
        brake = _open_loop(mini.brake, elapsed, initial.brake)
        if throttle is None or brake is None or _crawl(mini):
            machine_throttle, machine_brake = self.speed_controller.pedals(
                state.time_s, state.speed_m_per_s, state.ay_m_per_s2
            )
            throttle = machine_throttle if throttle is None else throttle
            brake = machine_brake if brake is None else brake
        clutch = _open_loop(mini.clutch, elapsed, initial.clutch)
        if isinstance(mini.gear, Machine):
            previous_gear = (self._last or initial).gear
            gear, shift_clutch, cut = self.shifter.update(
                state.time_s, state.engine_speed_rpm, previous_gear
            )
            clutch = shift_clutch if clutch is None else max(clutch, shift_clutch)
            throttle = 0.0 if cut else throttle
        else:
            gear = int(round(mini.gear.evaluate(elapsed, initial.gear)))
            if clutch is None:  # a crawl on the slipping clutch
                clutch = self.speed_controller.clutch_pedal()
        return DriverInputs(
            steering_wheel_rad=float(
                clamp(steering, -self.steering_limit_rad, self.steering_limit_rad)
            ),
            throttle=_unit(throttle),
            brake=_unit(brake),
            clutch=_unit(clutch),
            gear=int(clamp(gear, 0, self.top_gear)),
        )

    def _with_driver_signals(self, state: VehicleState) -> VehicleState:
        """``state`` with the driver's signals (``DRIVER_SIGNALS`` of
        :mod:`fsae_mbs.drivers.signals`) in front of its channels."""
        projection = self._project(state)
        slip = math.atan2(state.vy_m_per_s, state.vx_m_per_s) if state.speed_m_per_s > 0.1 else 0.0
        heading_error = _wrap(state.yaw_rad - projection.heading_rad)
        extra = {
            "path_s_m": projection.s_m,
            "path_offset_m": projection.lateral_offset_m,
            "abs_path_offset_m": abs(projection.lateral_offset_m),
            "path_heading_error_rad": heading_error,
            "side_slip_rad": slip,
            "side_slip_deg": math.degrees(slip),
            "mini_event_index": float(max(self._index, 0)),
        }
        return _with_channels(state, _Extended(extra, state.channels))

    def _project(self, state: VehicleState) -> Projection:
        """Where the car stands on the path, tracked in order (once per step: the path
        follower steers from the same projection)."""
        hint = None if self._projection is None else self._projection.s_m
        self._projection = self.path.project(state.x_m, state.y_m, hint)
        return self._projection

    def _record(self, state: VehicleState, inputs: DriverInputs) -> None:
        channels = state.channels
        demand = self.path_follower.last_curvature_demand_per_m if self.path_follower else 0.0
        values = (
            state.time_s, state.x_m, state.y_m, state.yaw_rad, state.vx_m_per_s,
            state.vy_m_per_s, state.speed_m_per_s, state.yaw_rate_rad_per_s, state.ax_m_per_s2,
            state.ay_m_per_s2, state.distance_m, state.engine_speed_rpm,
            channels["side_slip_rad"], channels["path_s_m"], channels["path_offset_m"],
            inputs.steering_wheel_rad, inputs.throttle, inputs.brake, inputs.clutch,
            float(inputs.gear), float(self._index), demand,
        )  # fmt: skip
        for samples, value in zip(self._trace_lists, values, strict=True):
            samples.append(value)


class _Extended(Mapping):
    """The driver's own signals in front of the model's channels (read lazily)."""

    def __init__(self, extra: dict, base: Mapping):
        self._extra, self._base = extra, base

    def __getitem__(self, key):
        if key in self._extra:
            return self._extra[key]
        return self._base[key]

    def __contains__(self, key) -> bool:
        return key in self._extra or key in self._base

    def __iter__(self):
        yield from self._extra
        yield from (key for key in self._base if key not in self._extra)

    def __len__(self) -> int:
        return len(self._extra) + sum(1 for key in self._base if key not in self._extra)


def _with_channels(state: VehicleState, channels: Mapping) -> VehicleState:
    """``dataclasses.replace(state, channels=channels)`` at a fifth of the cost: a shallow
    copy (the state is plain data, with no ``__post_init__``)."""
    copy = object.__new__(type(state))
    copy.__dict__.update(state.__dict__, channels=channels)
    return copy


def _timed_out(mini: MiniEvent) -> str:
    """The reason of a mini-event that did not end in time (saying so when it held every
    control)."""
    why = f"did not end within {mini.max_duration_s:g} s"
    if mini.holds_controls:
        why = f"names no channels, so it held the previous controls; {why}"
    return f"mini-event '{mini.name}' {why}"


def _crawl(mini: MiniEvent) -> bool:
    """Clutch (not gear) under machine control: the speed controller slips the clutch."""
    return isinstance(mini.clutch, Machine) and not isinstance(mini.gear, Machine)


def _open_loop(control, elapsed_s: float, initial: float) -> float | None:
    """Value of an open-loop control, None for machine control."""
    return None if isinstance(control, Machine) else control.evaluate(elapsed_s, initial)


def _unit(value: float) -> float:
    return float(clamp(value, 0.0, 1.0))


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def steering_ratio_estimate(vehicle) -> float:
    """Road-wheel / steering-wheel angle near centre from the front geometry (tau_s).

    The upright turns about its kingpin axis (``lca_outer`` to ``uca_outer``); a rack
    displacement dy along y moves ``tierod_inner``, and the tie rod's fixed length gives
    the upright's rotation: d(delta) / dy = u_y / (u . (k x r)), with u along the tie rod,
    k the kingpin unit vector and r from the axis to ``tierod_outer``. First-order,
    design position, left wheel (ISO 8855: positive steers left).
    """
    points = vehicle.front.points("left")
    lower, upper = points["lca_outer"], points["uca_outer"]
    axis = (upper - lower) / np.linalg.norm(upper - lower)
    tie_rod = points["tierod_outer"] - points["tierod_inner"]
    u = tie_rod / np.linalg.norm(tie_rod)
    arm = points["tierod_outer"] - lower
    wheel_per_rack = u[1] / float(u @ np.cross(axis, arm))
    rack_per_wheel = vehicle.steering.rack_travel_per_steering_wheel_m_per_rad
    return abs(wheel_per_rack * rack_per_wheel)
