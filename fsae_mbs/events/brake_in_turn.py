"""Braking in a turn (docs/procedures.md, Braking in a turn; after ISO 7975): from a steady
bend, throttle off and the brake applied with the steering held, then the brake released
gradually while still turning; the yaw-rate and side-slip changes and the path deviation
1 s after the brake onset, and the minimum vertical load on each rear wheel.

Passes when the sequence completes (a spin fails it).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fsae_mbs.drivers import (
    HOLD,
    Constant,
    EndCondition,
    Event,
    MiniEvent,
    Ramp,
    Road,
    SpinAbort,
    Step,
    time_over,
)
from fsae_mbs.events import analysis, bend
from fsae_mbs.events.definition import EventDefinition
from fsae_mbs.events.formatting import number
from fsae_mbs.events.procedure import road_friction
from fsae_mbs.events.runner import EventRun, Verdict
from fsae_mbs.result import Outcome
from fsae_mbs.units import KPH, G

NAME = "brake-in-turn"


@dataclass(frozen=True)
class BrakeInTurn:
    """Left circle of 15 m at 1.0 g; throttle off and brake pedal to ``brake_pedal`` in
    0.2 s, held 1 s, then released linearly over 1.5 s; steering held from the bend on."""

    radius_m: float = 15.0
    lat_acc_g: float = 1.0
    straight_m: float = 10.0
    steady_window_s: float = 1.0
    steady_tolerance_deg_per_s: float = 0.5
    min_settle_s: float = 3.0
    max_settle_s: float = 15.0
    brake_pedal: float = 0.5  #: pedal travel 0-1 (1 locks the wheels on the FSAE road)
    brake_step_s: float = 0.2
    throttle_off_s: float = 0.1
    brake_hold_s: float = 1.0
    release_s: float = 1.5
    response_after_s: float = 1.0  #: ISO 7975 reads the response 1 s after the onset
    stop_speed_kph: float = 10.0  #: the manoeuvre ends below this speed
    max_side_slip_deg: float = 30.0
    road_friction: float | None = None  #: None: the vehicle's road
    gear: int | None = None

    def quick(self) -> BrakeInTurn:
        return dataclasses.replace(self, straight_m=5.0, steady_window_s=0.5, min_settle_s=1.5,
                                   release_s=1.0)  # fmt: skip

    @property
    def speed_m_per_s(self) -> float:
        return bend.bend_speed_m_per_s(self.radius_m, self.lat_acc_g)

    @property
    def end_time_s(self) -> float:
        """How long the model may run, s."""
        return self.max_settle_s + self.brake_hold_s + self.release_s + 1.0

    def event(self, vehicle) -> Event:
        speed = self.speed_m_per_s
        slow = EndCondition("speed_kph", "<", self.stop_speed_kph)
        braking = MiniEvent(
            "braking", (time_over(self.brake_hold_s), slow), steering=HOLD,
            throttle=Step(0.0, self.throttle_off_s),
            brake=Step(self.brake_pedal, self.brake_step_s),
            clutch=Step(1.0, self.throttle_off_s), gear=HOLD,
            max_duration_s=self.brake_hold_s + 1.0,
        )  # fmt: skip
        release = MiniEvent(
            "release", (time_over(self.release_s), slow), steering=HOLD,
            throttle=Constant(0.0), brake=Ramp(-self.brake_pedal / self.release_s),
            max_duration_s=self.release_s + 1.0,
        )  # fmt: skip
        return Event(
            NAME, (bend.settle(self, vehicle, speed), braking, release),
            aborts=(SpinAbort(self.max_side_slip_deg),),
            path=bend.bend_path(self.straight_m, self.radius_m),
            initial_speed_m_per_s=speed, initial_gear=bend.gear_of(self, vehicle, speed),
            road=Road(friction_scale=road_friction(self, vehicle)),
            description=f"braking at pedal {self.brake_pedal:g} on R = {self.radius_m:g} m",
        )  # fmt: skip


def judge(verdict: Verdict, summary: dict, run: EventRun) -> Verdict:
    """Failed when the braking never started; error without normal-force channels."""
    if summary["brake_time_s"] is None and verdict.passed:
        verdict.fail("the braking never started")
    if summary["min_fz_rl_n"] is None and verdict.passed:
        verdict.error("the model gave no normal-force channels")
    return verdict


def figures(run: EventRun) -> dict:
    """The steady bend, the response 1 s after the onset, deceleration, rear loads."""
    output, procedure = run.output, run.procedure
    trace = output.trace
    time_s = trace["time_s"]
    values: dict = {"radius_m": procedure.radius_m, "brake_pedal": procedure.brake_pedal}
    settled = bend.record(output, "bend")
    end = time_s[-1] if settled is None or settled.end_time_s is None else settled.end_time_s
    values.update(bend.steady_figures(trace, end, procedure.steady_window_s))
    braking = bend.record(output, "braking")
    start = None if braking is None else braking.start_time_s
    values["brake_time_s"] = start
    names = bend.change_figures(trace, "braking", time_s[0], 0.0)
    values.update(dict.fromkeys(names))
    values.update(dict.fromkeys(("mean_deceleration_g", "min_fz_rl_n", "min_fz_rr_n",
                                 "min_fz_fl_n", "min_fz_fr_n")))  # fmt: skip
    if start is None:
        return values
    after = min(start + procedure.response_after_s, float(time_s[-1]))
    values.update(bend.change_figures(trace, "braking", start, after - start))
    window = (time_s >= start) & (time_s <= after)
    values["mean_deceleration_g"] = float(-np.mean(trace["ax_m_per_s2"][window]) / G)
    values["end_speed_kph"] = float(trace["speed_m_per_s"][-1] / KPH)
    values["max_side_slip_deg"] = float(np.degrees(np.max(np.abs(trace["side_slip_rad"]))))
    model = output.channels
    model_time = model.get("time_s") if model else None
    if model_time is not None:
        loads = bend.normal_loads(model, model_time[model_time >= start])
        if loads is not None:
            values.update({f"min_fz_{code}_n": float(np.min(f)) for code, f in loads.items()})
    slip_rate = analysis.rate_of(time_s, np.degrees(trace["side_slip_rad"]))
    values["side_slip_rate_rms_deg_per_s"] = analysis.rms(slip_rate[time_s >= start])
    return values


def key_figures(summary: dict) -> str:
    """The braking-in-a-turn line of the events table."""
    return (
        f"dr {number(summary.get('braking_yaw_rate_change_deg_per_s'), '{:+.1f}')} deg/s, "
        f"path {number(summary.get('braking_path_deviation_m'), '{:+.2f}')} m, "
        f"min Fz rl {number(summary.get('min_fz_rl_n'), '{:.0f}')} "
        f"rr {number(summary.get('min_fz_rr_n'), '{:.0f}')} N"
    )


def write_plots(outcome: Outcome, folder: Path) -> list[Path]:
    """``brake_in_turn.png``: inputs, response and normal forces, the brake onset marked."""
    mark = outcome.summary.get("brake_time_s")
    return bend.motion_plot(outcome, folder, "brake_in_turn.png",
                            "Braking in a turn (steering held)", [mark], loads=True)  # fmt: skip


EVENT = EventDefinition(
    name=NAME,
    title="braking in a bend: yaw change, rear wheel loads",
    procedure=BrakeInTurn,
    analysis=figures,
    verdict=judge,
    key_figures=key_figures,
    plots=write_plots,
    progress_line=lambda p: f"brake in turn: pedal {p.brake_pedal:g} on R = {p.radius_m:g} m",
    order=150,
)
