"""Kerb strike while steering (docs/procedures.md, Kerb strike): in a steady left bend the
inner (left) wheels run over a 50 mm kerb, the steering held; the peak and RMS vertical
loads, wheel lift and the yaw disturbance.

The kerb is the full model's :class:`~fsae_mbs.mbs.road.Kerb`, a raised-cosine strip
across x: it lies at the top of the circle (where the car runs along -x) and spans only
the inner wheels' side of the driving line. Passes when the run completes (a spin fails
it; a wheel lift is a figure, not a failure).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fsae_mbs.drivers import (
    HOLD,
    Constant,
    EndCondition,
    Event,
    Machine,
    MiniEvent,
    Road,
    SpinAbort,
)
from fsae_mbs.events import analysis, bend
from fsae_mbs.events import channels as ch
from fsae_mbs.events.definition import EventDefinition
from fsae_mbs.events.formatting import number
from fsae_mbs.events.procedure import road_friction
from fsae_mbs.events.runner import EventRun, Verdict
from fsae_mbs.result import Outcome

NAME = "kerb-strike"
#: A tyre below this normal force counts as lifted, N.
LIFT_FORCE_N = 1.0
#: Recording interval of the model channels: the kerb passes under a wheel in ~50 ms, s.
OUTPUT_INTERVAL_S = 0.002


@dataclass(frozen=True)
class KerbStrike:
    """Left circle of 15 m at 0.8 g; steering held from 4 m before the kerb (50 mm high,
    0.5 m long, under the inner wheels) to 8 m after it."""

    radius_m: float = 15.0
    lat_acc_g: float = 0.8
    straight_m: float = 10.0
    kerb_height_m: float = 0.05
    kerb_length_m: float = 0.5
    kerb_width_m: float = 1.0  #: of the full-height strip, beyond the inner wheels' line
    kerb_edge_m: float = 0.05
    kerb_overlap_m: float = 0.3  #: the strip reaches this far past the inner wheels' line
    hold_before_m: float = 4.0  #: the steering is held from this far before the kerb
    run_out_m: float = 8.0
    max_side_slip_deg: float = 25.0
    road_friction: float | None = None  #: None: the vehicle's road
    gear: int | None = None

    def quick(self) -> KerbStrike:
        return dataclasses.replace(self, straight_m=3.0, run_out_m=5.0)

    @property
    def speed_m_per_s(self) -> float:
        return bend.bend_speed_m_per_s(self.radius_m, self.lat_acc_g)

    @property
    def kerb_s_m(self) -> float:
        """Path position of the kerb (the top of the circle), m."""
        return self.straight_m + math.pi * self.radius_m

    @property
    def end_time_s(self) -> float:
        return (self.kerb_s_m + self.run_out_m) / self.speed_m_per_s * 1.5 + 2.0

    def road_parameters(self, vehicle) -> dict:
        """The :class:`~fsae_mbs.mbs.road.Kerb` under the inner wheels at the circle's top.

        There the line runs along -x at y = 2 R and the left wheels are at y = 2 R - t/2
        (t: the front track); the strip runs from ``kerb_width_m`` beyond that line to
        ``kerb_overlap_m`` short of the driving line, clear of the outer wheels.
        """
        top_y = 2.0 * self.radius_m
        inner = top_y - 0.5 * vehicle.front.track_m
        return {
            "x_start_m": self.straight_m - 0.5 * self.kerb_length_m,
            "length_m": self.kerb_length_m,
            "height_m": self.kerb_height_m,
            "y_min_m": inner - self.kerb_width_m,
            "y_max_m": inner + self.kerb_overlap_m,
            "edge_m": self.kerb_edge_m,
        }

    def event(self, vehicle) -> Event:
        speed = self.speed_m_per_s
        gear = bend.gear_of(self, vehicle, speed)
        approach = MiniEvent(
            "bend", (EndCondition("path_s_m", ">", self.kerb_s_m - self.hold_before_m),),
            steering=Machine(), throttle=Machine(speed), brake=Machine(speed),
            clutch=Constant(0.0), gear=Constant(gear), max_duration_s=self.end_time_s,
        )  # fmt: skip
        strike = MiniEvent(
            "kerb", (EndCondition("path_s_m", ">", self.kerb_s_m + self.run_out_m),),
            steering=HOLD, throttle=Machine(speed), brake=Machine(speed),
            max_duration_s=(self.hold_before_m + self.run_out_m) / speed * 3.0 + 1.0,
        )  # fmt: skip
        road = Road("kerb", road_friction(self, vehicle), self.road_parameters(vehicle))
        return Event(
            NAME, (approach, strike), aborts=(SpinAbort(self.max_side_slip_deg),),
            path=bend.bend_path(self.straight_m, self.radius_m, turns=1.0),
            initial_speed_m_per_s=speed, initial_gear=gear, road=road,
            description=f"{self.kerb_height_m * 1e3:g} mm kerb under the inner wheels on "
            f"R = {self.radius_m:g} m at {self.lat_acc_g:g} g",
        )  # fmt: skip


def judge(verdict: Verdict, summary: dict, run: EventRun) -> Verdict:
    """Failed when the car never reached the kerb; error without normal-force channels."""
    if summary["kerb_time_s"] is None and verdict.passed:
        verdict.fail("the car never reached the kerb")
    elif summary["max_fz_fl_n"] is None and verdict.passed:
        verdict.error("the model gave no normal-force channels")
    return verdict


def figures(run: EventRun) -> dict:
    """Over the held-steering part: per tyre the peak, minimum, RMS and RMS variation of
    the normal force and the time lifted; the yaw disturbance against the value before."""
    output, procedure = run.output, run.procedure
    trace = output.trace
    time_s = trace["time_s"]
    strike = bend.record(output, "kerb")
    start = None if strike is None else strike.start_time_s
    values: dict = {"kerb_height_m": procedure.kerb_height_m, "kerb_time_s": start,
                    "radius_m": procedure.radius_m}  # fmt: skip
    items = ("max_fz_{}_n", "min_fz_{}_n", "fz_rms_{}_n", "fz_variation_rms_{}_n",
             "lift_time_{}_s")  # fmt: skip
    values.update(dict.fromkeys(item.format(code) for item in items for code in ch.CODES))
    values.update(dict.fromkeys(("wheel_lift", "yaw_rate_disturbance_deg_per_s",
                                 "steady_yaw_rate_deg_per_s")))  # fmt: skip
    if start is None:
        return values
    before = (time_s >= start - 0.3) & (time_s <= start)
    yaw_deg = np.degrees(trace["yaw_rate_rad_per_s"])
    steady_yaw = float(np.mean(yaw_deg[before])) if before.any() else float(yaw_deg[0])
    held = time_s >= start
    values["steady_yaw_rate_deg_per_s"] = steady_yaw
    values["yaw_rate_disturbance_deg_per_s"] = float(np.max(np.abs(yaw_deg[held] - steady_yaw)))
    values["max_side_slip_deg"] = float(np.degrees(np.max(np.abs(trace["side_slip_rad"]))))
    model = output.channels
    model_time = model.get("time_s") if model else None
    if model_time is None:
        return values
    window = model_time >= start
    loads = bend.normal_loads(model, model_time[window])
    if loads is None:
        return values
    ahead = model_time[(model_time >= start - 0.3) & (model_time <= start)]
    quiet = bend.normal_loads(model, ahead) if ahead.size else None
    step = float(np.median(np.diff(model_time))) if model_time.size > 1 else 0.0
    lifted = False
    for code, force in loads.items():
        level = float(np.mean(quiet[code])) if quiet is not None else float(force[0])
        values[f"max_fz_{code}_n"] = float(np.max(force))
        values[f"min_fz_{code}_n"] = float(np.min(force))
        values[f"fz_rms_{code}_n"] = analysis.rms(force)
        values[f"fz_variation_rms_{code}_n"] = analysis.rms(force - level)
        values[f"lift_time_{code}_s"] = float(np.sum(force < LIFT_FORCE_N) * step)
        lifted = lifted or bool(np.any(force < LIFT_FORCE_N))
    values["wheel_lift"] = lifted
    return values


def key_figures(summary: dict) -> str:
    """The kerb strike's line of the events table."""
    return (
        f"max Fz fl {number(summary.get('max_fz_fl_n'), '{:.0f}')} "
        f"rl {number(summary.get('max_fz_rl_n'), '{:.0f}')} N, "
        f"RMS fl {number(summary.get('fz_rms_fl_n'), '{:.0f}')} "
        f"rl {number(summary.get('fz_rms_rl_n'), '{:.0f}')} N, "
        f"dr {number(summary.get('yaw_rate_disturbance_deg_per_s'), '{:.1f}')} deg/s"
    )


def write_plots(outcome: Outcome, folder: Path) -> list[Path]:
    """``kerb_strike.png``: inputs, response and normal forces, the held part marked."""
    mark = outcome.summary.get("kerb_time_s")
    return bend.motion_plot(outcome, folder, "kerb_strike.png",
                            "Kerb strike while steering (inner wheels)", [mark],
                            loads=True)  # fmt: skip


EVENT = EventDefinition(
    name=NAME,
    title="50 mm kerb in a bend: wheel loads, lift, yaw",
    procedure=KerbStrike,
    analysis=figures,
    verdict=judge,
    key_figures=key_figures,
    plots=write_plots,
    progress_line=lambda p: f"kerb strike: {p.kerb_height_m * 1e3:g} mm on R = {p.radius_m:g} m",
    order=160,
    output_interval_s=OUTPUT_INTERVAL_S,
)
