"""Brake test (docs/procedures.md, Brake test): 95 m straight, launch, first-gear run to
65.7 km/h, full stop; the wheel lock times and the stopping distance.

Passes when every wheel locks before the stop and the car stops within the straight. A
wheel locks when its slip ratio stays at or below -0.9 for 50 ms while the car moves faster
than 1.5 m/s (:func:`fsae_mbs.events.wheel_lock.lock_times`, through :func:`wheel_locks`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fsae_mbs.drivers import (
    HOLD,
    Constant,
    EndCondition,
    Event,
    LeftPathAbort,
    MiniEvent,
    Road,
    SpinAbort,
    Step,
)
from fsae_mbs.drivers import Path as DrivingLine
from fsae_mbs.events import analysis, plots, wheel_lock
from fsae_mbs.events import channels as ch
from fsae_mbs.events.definition import EventDefinition
from fsae_mbs.events.formatting import number
from fsae_mbs.events.procedure import road_friction, standing_start
from fsae_mbs.events.runner import EventRun, Verdict
from fsae_mbs.mbs.settings import SimulationSettings
from fsae_mbs.result import Outcome
from fsae_mbs.units import KPH

#: Recording interval of the brake test's model channels (wheel lock times), s: the
#: full model's step (recording finer makes the backend integrate finer: at 1 ms the lock
#: delay after the brake goes on is the same 0.385 s, at five times the cost).
LOCK_RESOLUTION_S = SimulationSettings.step_s


@dataclass(frozen=True)
class BrakeTest:
    """95 m straight on the vehicle's road: launch, first-gear run to 65.7 km/h, full stop.

    ``launch_speed_rpm`` None takes the car's ``powertrain.launch_speed_rpm``.
    """

    length_m: float = 95.0
    road_friction: float | None = None  #: None: the vehicle's road
    launch_speed_rpm: float | None = None
    clutch_throttle_step_s: float = 3.0
    release_s: float = 0.1
    throttle_step_s: float = 0.5
    brake_speed_kph: float = 65.7
    throttle_off_s: float = 0.5
    brake_delay_s: float = 0.5
    brake_step_s: float = 0.2
    clutch_in_s: float = 0.5
    stop_speed_kph: float = 0.36
    #: quick variant: start the braking mini-event at ``brake_speed_kph`` (no launch run)
    rolling_start: bool = False

    def quick(self) -> BrakeTest:
        return dataclasses.replace(self, rolling_start=True)

    @property
    def end_time_s(self) -> float:
        """How long the model may run, s."""
        return 6.0 if self.rolling_start else 25.0

    def event(self, vehicle) -> Event:
        braking = MiniEvent(
            "braking",
            (EndCondition("speed_kph", "<", self.stop_speed_kph),),
            steering=Constant(0.0),
            throttle=Step(0.0, self.throttle_off_s),
            brake=Step(1.0, self.brake_step_s, start_s=self.brake_delay_s),
            clutch=Step(1.0, self.clutch_in_s),
            gear=HOLD,
            max_duration_s=15.0,
        )
        if self.rolling_start:
            minis, speed = [braking], self.brake_speed_kph * KPH
        else:
            to_speed = EndCondition("speed_kph", ">", self.brake_speed_kph)
            start = standing_start(self, vehicle, "acceleration", to_speed, 20.0)
            minis, speed = [*start, braking], 0.0
        straight = DrivingLine([0.0, self.length_m + 50.0], [0.0, 0.0], [0.0, 0.0],
                               name="brake straight")  # fmt: skip
        return Event(
            "brake", tuple(minis), aborts=(SpinAbort(), LeftPathAbort(3.0)), path=straight,
            initial_speed_m_per_s=speed, initial_gear=1,
            road=Road(friction_scale=road_friction(self, vehicle)),
            description="brake test: all four wheels lock before the stop",
        )  # fmt: skip


def figures(run: EventRun) -> dict:
    """The initial speed of the braking, the stopping distance, each wheel's lock time and
    delay after the brake onset, the distance used."""
    output, procedure, vehicle = run.output, run.procedure, run.vehicle
    trace = output.trace
    braking = next((r for r in output.driver.log if r.name == "braking"), None)
    brake_start = braking.start_time_s if braking else math.inf
    stop = analysis.stopping_distance_m(
        trace["time_s"],
        trace["distance_m"],
        trace["brake"],
        trace["speed_m_per_s"],
        procedure.stop_speed_kph * KPH,
    )
    values = {
        "initial_speed_kph": float(braking.start_speed_m_per_s / KPH) if braking else None,
        **stop,
        "brake_balance_front": vehicle.setup.brake_balance_front,
    }
    speeds = wheel_and_car_speeds(output.channels, trace)
    if speeds is None:
        return {**values, "all_locked": False, "lock_time_s": dict.fromkeys(ch.CODES)}
    locks = wheel_locks(*speeds, brake_start, loaded_radius_m(vehicle))
    values["lock_time_s"] = locks
    values["lock_delay_s"] = {
        code: (None if t is None else analysis.ms(t - (stop["brake_start_time_s"] or brake_start)))
        for code, t in locks.items()
    }
    values["all_locked"] = all(t is not None for t in locks.values())
    if values["stopping_distance_m"] is not None:
        values["total_distance_m"] = float(trace["distance_m"][-1])
    return values


def judge(verdict: Verdict, summary: dict, run: EventRun) -> Verdict:
    """Error without wheel-spin channels; failed when the car needed more than the
    straight or a wheel did not lock."""
    output = run.output
    if wheel_and_car_speeds(output.channels, output.trace) is None:
        verdict.error("the model gave no wheel-spin channels")
        return verdict
    length = run.procedure.length_m
    used = summary.get("total_distance_m")
    if used is not None and used > length:
        verdict.fail(f"needed {used:.1f} m of a {length:g} m straight")
    if not summary["all_locked"]:
        free = [code for code, t in summary["lock_time_s"].items() if t is None]
        verdict.fail(f"not every wheel locked ({', '.join(free)} did not){_why(free, run)}")
    return verdict


def _why(free: list[str], run: EventRun) -> str:
    """Why wheels rolled to the stop: their axle's brake torque at full pedal (a FAIL of the
    test's criterion, not a model error; docs/procedures.md)."""
    total = run.vehicle.brakes.max_total_torque_nm
    balance = run.vehicle.setup.brake_balance_front
    shares = {"front": balance, "rear": 1.0 - balance}
    rolling = [axle for axle in shares if all(f"{axle[0]}{side}" in free for side in "lr")]
    if not rolling:
        return ""
    gets = " and ".join(f"the {axle} axle gets {shares[axle] * total:.0f} N m" for axle in rolling)
    return (
        f": at full pedal {gets} of brake torque (brake_balance_front {balance:.2f} of "
        f"[brakes] max_total_torque_nm {total:.0f} N m), less than the tyres carry, so those "
        "wheels rolled to the stop; the test asks all four to lock"
    )


def wheel_and_car_speeds(model, trace):
    """(time, car speed, wheel spins) on the model's time base (the trace's without one):
    s, m/s, rad/s per corner; None when the model gives no wheel-spin channels."""
    model_time = None if model is None or ch.TIME not in model else model[ch.TIME]
    time_s = model_time if model_time is not None else trace["time_s"]
    spins = ch.channels_at(model, ch.WHEEL_SPIN, time_s)
    if spins is None:
        return None
    car_speed = np.interp(time_s, trace["time_s"], trace["speed_m_per_s"])
    return time_s, car_speed, spins


def wheel_locks(time_s, car_speed_m_per_s, spins, brake_start_s: float, radius_m: float):
    """Each wheel's lock time after ``brake_start_s`` (to 0.1 ms), s, or None when it never
    locks: its slip ratio from spin x ``radius_m`` against the car speed stays at or below
    :data:`~fsae_mbs.events.wheel_lock.LOCK_SLIP_RATIO` for
    :data:`~fsae_mbs.events.wheel_lock.MIN_LOCK_DURATION_S` while the car moves faster than
    :data:`~fsae_mbs.events.wheel_lock.MIN_MOVING_SPEED_M_PER_S`."""
    slips = wheel_lock.slip_ratios(car_speed_m_per_s, spins, radius_m)
    locks = wheel_lock.lock_times(time_s, car_speed_m_per_s, slips, start_time_s=brake_start_s)
    return {code: analysis.ms(t) for code, t in locks.items()}


def loaded_radius_m(vehicle) -> float:
    """Loaded tyre radius at design: the wheel centre height (reference car: 232.45 mm)."""
    return float(vehicle.front.hardpoints["wheel_center"].position[2])


def key_figures(summary: dict) -> str:
    """The brake test's line of the events table."""
    locks = summary.get("lock_time_s") or {}
    return (
        "locks "
        + " ".join(f"{k} {number(v, '{:.3f}')}" for k, v in locks.items())
        + f" s, stop {number(summary.get('stopping_distance_m'), '{:.1f}')} m"
    )


def write_plots(outcome: Outcome, folder: Path, radius_m: float) -> list[Path]:
    """``wheel_speeds.png``: wheel speeds (spin x ``radius_m``) against car speed and time."""
    trace = outcome.channels.get("driver_trace")
    speeds = None if trace is None else wheel_and_car_speeds(outcome.channels.get("result"), trace)
    if speeds is None:
        return []
    time_s, car_speed, spins = speeds
    wheel_speeds = {code: spin * radius_m for code, spin in spins.items()}
    locks = outcome.summary["lock_time_s"]
    return [brake_plot(time_s, car_speed, wheel_speeds, locks, Path(folder) / "wheel_speeds.png")]


def brake_plot(time_s, speed_m_per_s, wheel_speeds_m_per_s: Mapping[str, np.ndarray],
               lock_times_s: Mapping[str, float | None], file: Path) -> Path:  # fmt: skip
    """Wheel speeds (spin x loaded radius) against car speed, and against time, with the
    lock points marked."""
    figure, (by_speed, by_time) = plots.new_figure(2)
    car_kph = np.asarray(speed_m_per_s) / KPH
    for code, wheel in wheel_speeds_m_per_s.items():
        wheel_kph = np.asarray(wheel) / KPH
        style = plots.CORNER_STYLE.get(code, "-")
        by_speed.plot(car_kph, wheel_kph, style, label=code)
        by_time.plot(time_s, wheel_kph, style, label=code)
        lock = lock_times_s.get(code)
        if lock is not None:
            at = int(np.searchsorted(time_s, lock))
            at = min(at, len(time_s) - 1)
            by_speed.plot(car_kph[at], wheel_kph[at], "kx")
            by_time.plot(time_s[at], wheel_kph[at], "kx")
    by_time.plot(time_s, car_kph, "k:", label="car")
    by_speed.set(xlabel="car speed [km/h]", ylabel="wheel speed [km/h]",
                 title="Brake test: wheel speeds (x = lock)")  # fmt: skip
    by_time.set(xlabel="time [s]", ylabel="speed [km/h]")
    for axis in (by_speed, by_time):
        axis.legend()
        axis.grid(True, alpha=0.3)
    return plots.save_figure(figure, file)


EVENT = EventDefinition(
    name="brake",
    title="brake test: wheel lock times, stopping distance",
    procedure=BrakeTest,
    analysis=figures,
    verdict=judge,
    key_figures=key_figures,
    plots=write_plots,
    plot_arguments=lambda run: {"radius_m": loaded_radius_m(run.vehicle)},
    progress_line=lambda p: (
        f"brake: {p.brake_speed_kph:g} km/h to a stop at road friction {p.road_friction:g}"
    ),
    suite="fsae",
    order=20,
    # the model records every LOCK_RESOLUTION_S, the lock times' resolution
    output_interval_s=LOCK_RESOLUTION_S,
)
