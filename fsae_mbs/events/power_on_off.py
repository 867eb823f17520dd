"""Power on / off in a bend (docs/procedures.md, Power on-off in a bend; after ISO 9816):
from a steady bend at high lateral acceleration, the throttle fully opened, released,
reopened, the steering held; the yaw-rate and path change after each throttle change and
the RMS of the side-slip rate.

Passes when the sequence completes (a spin fails it).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fsae_mbs.drivers import HOLD, Constant, Event, MiniEvent, Road, SpinAbort, Step, time_over
from fsae_mbs.events import analysis, bend
from fsae_mbs.events.definition import EventDefinition
from fsae_mbs.events.formatting import number
from fsae_mbs.events.procedure import road_friction
from fsae_mbs.events.runner import EventRun, Verdict
from fsae_mbs.result import Outcome
from fsae_mbs.units import KPH

NAME = "power-on-off"
#: The throttle changes: mini-event name, summary prefix, throttle target.
PHASES = (("power on", "power_on", 1.0), ("power off", "power_off", 0.0),
          ("power on again", "power_on_again", 1.0))  # fmt: skip


@dataclass(frozen=True)
class PowerOnOff:
    """Left circle of 15 m at 1.0 g; throttle to full in 0.25 s, held 3 s, released for
    2 s, reopened for 2 s; steering held from the steady bend on."""

    radius_m: float = 15.0
    lat_acc_g: float = 1.0
    straight_m: float = 10.0
    steady_window_s: float = 1.0
    steady_tolerance_deg_per_s: float = 0.5  #: yaw-rate spread over the window
    min_settle_s: float = 3.0
    max_settle_s: float = 15.0
    throttle_step_s: float = 0.25  #: each throttle change (the source: under 0.3 s)
    power_on_s: float = 3.0
    power_off_s: float = 2.0
    power_on_again_s: float = 2.0
    response_after_s: float = 1.0  #: the changes are read this long after each step
    max_side_slip_deg: float = 30.0
    road_friction: float | None = None  #: None: the vehicle's road
    gear: int | None = None  #: None: the lowest gear with margin below the shift speed

    def quick(self) -> PowerOnOff:
        return dataclasses.replace(
            self, straight_m=5.0, steady_window_s=0.5, min_settle_s=1.5, power_on_s=1.5,
            power_off_s=1.5, power_on_again_s=1.0,
        )  # fmt: skip

    @property
    def speed_m_per_s(self) -> float:
        return bend.bend_speed_m_per_s(self.radius_m, self.lat_acc_g)

    @property
    def end_time_s(self) -> float:
        """How long the model may run, s."""
        return self.max_settle_s + self.power_on_s + self.power_off_s + self.power_on_again_s + 1.0

    def event(self, vehicle) -> Event:
        speed = self.speed_m_per_s
        held = dict(steering=HOLD, brake=Constant(0.0), clutch=Constant(0.0), gear=HOLD)
        durations = (self.power_on_s, self.power_off_s, self.power_on_again_s)
        changes = [
            MiniEvent(
                name,
                (time_over(duration),),
                throttle=Step(target, self.throttle_step_s),
                max_duration_s=duration + 1.0,
                **held,
            )  # fmt: skip
            for (name, _, target), duration in zip(PHASES, durations, strict=True)
        ]
        return Event(
            NAME, (bend.settle(self, vehicle, speed), *changes),
            aborts=(SpinAbort(self.max_side_slip_deg),),
            path=bend.bend_path(self.straight_m, self.radius_m, turns=3.0),
            initial_speed_m_per_s=speed, initial_gear=bend.gear_of(self, vehicle, speed),
            road=Road(friction_scale=road_friction(self, vehicle)),
            description=f"power on/off on R = {self.radius_m:g} m at {self.lat_acc_g:g} g",
        )  # fmt: skip


def judge(verdict: Verdict, summary: dict, run: EventRun) -> Verdict:
    """Failed when the car did not settle in the bend."""
    if summary["steady_lat_acc_g"] is None and verdict.passed:
        verdict.fail("the car did not settle in the bend")
    return verdict


def figures(run: EventRun) -> dict:
    """The steady bend, each throttle change's response and the RMS side-slip rate."""
    output, procedure = run.output, run.procedure
    trace = output.trace
    time_s = trace["time_s"]
    settled = bend.record(output, "bend")
    values: dict = {"radius_m": procedure.radius_m}
    if settled is None or settled.end_time_s is None:
        values.update(dict.fromkeys(bend.steady_figures(trace, time_s[-1], 1.0)))
    else:
        values.update(bend.steady_figures(trace, settled.end_time_s, procedure.steady_window_s))
    for name, prefix, _ in PHASES:
        started = bend.record(output, name)
        values[f"{prefix}_time_s"] = None if started is None else started.start_time_s
        complete = started is not None and started.start_time_s + procedure.response_after_s \
            <= time_s[-1]  # fmt: skip
        if complete:
            start = started.start_time_s
            values.update(bend.change_figures(trace, prefix, start, procedure.response_after_s))
        else:
            keys = bend.change_figures(trace, prefix, time_s[0], 0.0)
            values.update(dict.fromkeys(keys))
    first = values["power_on_time_s"]
    sequence = time_s >= (first if first is not None else math.inf)
    slip_rate = analysis.rate_of(time_s, np.degrees(trace["side_slip_rad"]))
    values["side_slip_rate_rms_deg_per_s"] = (
        analysis.rms(slip_rate[sequence]) if sequence.any() else None
    )
    values["max_side_slip_deg"] = float(np.degrees(np.max(np.abs(trace["side_slip_rad"]))))
    values["end_speed_kph"] = float(trace["speed_m_per_s"][-1] / KPH)
    return values


def key_figures(summary: dict) -> str:
    """The power on/off line of the events table."""
    return (
        f"power-off dr {number(summary.get('power_off_yaw_rate_change_deg_per_s'), '{:+.1f}')}"
        f" deg/s, path {number(summary.get('power_off_path_deviation_m'), '{:+.2f}')} m, "
        f"RMS dbeta/dt {number(summary.get('side_slip_rate_rms_deg_per_s'), '{:.2f}')} deg/s"
    )


def write_plots(outcome: Outcome, folder: Path) -> list[Path]:
    """``power_on_off.png``: inputs and response against time, the throttle changes marked."""
    summary = outcome.summary
    marks = [summary.get(f"{prefix}_time_s") for _, prefix, _ in PHASES]
    return bend.motion_plot(outcome, folder, "power_on_off.png",
                            "Power on / off in a bend (steering held)", marks)  # fmt: skip


EVENT = EventDefinition(
    name=NAME,
    title="throttle on/off in a bend: yaw and path change",
    procedure=PowerOnOff,
    analysis=figures,
    verdict=judge,
    key_figures=key_figures,
    plots=write_plots,
    progress_line=lambda p: f"power on/off: R = {p.radius_m:g} m at {p.lat_acc_g:g} g",
    order=140,
)
