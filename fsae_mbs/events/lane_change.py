"""Severe double lane change (docs/procedures.md, Double lane change; the ISO 3888-1
layout with its lengths scaled for a Formula SAE car): the path follower drives the centre
line through the lanes at constant speed; the peak yaw rate, side-slip and lateral offset,
the steering effort, and whether the car stayed within the cones.

Passes when the run completes and the car's width stays within each lane (the car's
centre of mass offset from the lane centre plus half the car's width, against half the
lane width; the body's yaw is not counted).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fsae_mbs.drivers import (
    Constant,
    EndCondition,
    Event,
    LeftPathAbort,
    Machine,
    MiniEvent,
    Road,
    SpinAbort,
)
from fsae_mbs.drivers import Path as DrivingLine
from fsae_mbs.events import analysis, bend, plots
from fsae_mbs.events.definition import EventDefinition
from fsae_mbs.events.formatting import number
from fsae_mbs.events.procedure import road_friction, select_gear
from fsae_mbs.events.runner import EventRun, Verdict
from fsae_mbs.result import Outcome
from fsae_mbs.units import KPH, G

NAME = "lane-change"
#: ISO 3888-1 sections: name, length m, lane width as (factor x car width + extra m), or
#: None for a transition without cones.
ISO_SECTIONS = (("entry", 15.0, (1.1, 0.25)), ("change", 30.0, None),
                ("offset", 25.0, (1.0, 1.0)), ("return", 25.0, None),
                ("exit", 15.0, (1.3, 0.25)))  # fmt: skip


@dataclass(frozen=True)
class LaneChange:
    """The ISO 3888-1 layout with every length x 0.6, lane offset 3.5 m (between lane
    centres), 50 km/h held by the speed controller, a 15 m lead-in and a 20 m run-out."""

    speed_kph: float = 50.0
    length_scale: float = 0.6
    offset_m: float = 3.5
    lead_in_m: float = 15.0
    run_out_m: float = 20.0
    max_offset_m: float = 2.0  #: far off the line: abort (the cones are long gone)
    max_side_slip_deg: float = 25.0
    road_friction: float | None = None  #: None: the vehicle's road
    gear: int | None = None

    def quick(self) -> LaneChange:
        return dataclasses.replace(self, lead_in_m=8.0, run_out_m=8.0)

    def sections(self) -> list[tuple[str, float, float, tuple | None]]:
        """(name, start x, end x, lane-width rule) of each section, m along x."""
        start, out = self.lead_in_m, []
        for name, length, width in ISO_SECTIONS:
            end = start + self.length_scale * length
            out.append((name, start, end, width))
            start = end
        return out

    @property
    def length_m(self) -> float:
        return self.sections()[-1][2] + self.run_out_m

    def lane_centre_m(self, x_m):
        """Lateral position of the centre line at ``x_m``: straight lanes joined by
        half-cosine transitions over the change and return sections, m."""
        x = np.asarray(x_m, float)
        (_, _, _, _), (_, c0, c1, _), _, (_, r0, r1, _), _ = self.sections()
        up = 0.5 * (1.0 - np.cos(np.pi * np.clip((x - c0) / (c1 - c0), 0.0, 1.0)))
        down = 0.5 * (1.0 - np.cos(np.pi * np.clip((x - r0) / (r1 - r0), 0.0, 1.0)))
        return self.offset_m * (up - down)

    def path(self) -> DrivingLine:
        x = np.arange(0.0, self.length_m + 0.05, 0.05)
        return DrivingLine(x, self.lane_centre_m(x), name="double lane change")

    @property
    def end_time_s(self) -> float:
        return self.length_m / (self.speed_kph * KPH) * 2.0 + 2.0

    def event(self, vehicle) -> Event:
        speed = self.speed_kph * KPH
        gear = self.gear or select_gear(vehicle.powertrain, speed)
        drive = MiniEvent(
            "lane change", (EndCondition("x_m", ">", self.length_m - 1.0),),
            steering=Machine(), throttle=Machine(speed), brake=Machine(speed),
            clutch=Constant(0.0), gear=Constant(gear), max_duration_s=self.end_time_s,
        )  # fmt: skip
        return Event(
            NAME, (drive,),
            aborts=(SpinAbort(self.max_side_slip_deg), LeftPathAbort(self.max_offset_m)),
            path=self.path(), initial_speed_m_per_s=speed, initial_gear=gear,
            road=Road(friction_scale=road_friction(self, vehicle)),
            description=f"double lane change at {self.speed_kph:g} km/h",
        )  # fmt: skip


def car_width_m(vehicle) -> float:
    """The car's width: the wider track plus one tyre width, m."""
    return max(vehicle.front.track_m, vehicle.rear.track_m) + vehicle.tyre.width


def judge(verdict: Verdict, summary: dict, run: EventRun) -> Verdict:
    """Failed when the car's width left a lane."""
    if verdict.passed and summary["cones_hit"]:
        worst = summary["min_cone_margin_m"]
        verdict.fail(f"outside a lane: {-worst:.2f} m over the cones")
    return verdict


def figures(run: EventRun) -> dict:
    """Peaks, steering effort and the cone margins of each lane (m; negative: a cone hit)."""
    trace, procedure, width_m = run.output.trace, run.procedure, car_width_m(run.vehicle)
    time_s = trace["time_s"]
    steering_deg = np.degrees(trace["steering_wheel_rad"])
    steering_rate = analysis.rate_of(time_s, steering_deg)
    x, y = trace["x_m"], trace["y_m"]
    values = {
        "speed_kph": procedure.speed_kph,
        "car_width_m": width_m,
        "max_yaw_rate_deg_per_s": float(np.degrees(np.max(np.abs(trace["yaw_rate_rad_per_s"])))),
        "max_side_slip_deg": float(np.degrees(np.max(np.abs(trace["side_slip_rad"])))),
        "max_lat_acc_g": float(np.max(np.abs(trace["ay_m_per_s2"])) / G),
        "max_path_offset_m": float(np.max(np.abs(trace["path_offset_m"]))),
        "max_steering_wheel_deg": float(np.max(np.abs(steering_deg))),
        "max_steering_wheel_rate_deg_per_s": float(np.max(np.abs(steering_rate))),
        "steering_wheel_rate_rms_deg_per_s": analysis.rms(steering_rate),
        "end_speed_kph": float(trace["speed_m_per_s"][-1] / KPH),
    }
    margins = {}
    for name, start, end, rule in procedure.sections():
        inside = (x >= start) & (x <= end)
        if rule is None:
            continue
        if not inside.any():
            margins[name] = None
            continue
        lane_width = rule[0] * width_m + rule[1]
        offset = np.abs(y[inside] - procedure.lane_centre_m(x[inside]))
        margins[name] = float(0.5 * (lane_width - width_m) - np.max(offset))
        values[f"lane_width_{name}_m"] = lane_width
    for name, margin in margins.items():
        values[f"cone_margin_{name}_m"] = margin
    known = [m for m in margins.values() if m is not None]
    values["min_cone_margin_m"] = min(known) if known else None
    values["cones_hit"] = bool(len(known) < len(margins) or min(known) < 0.0)
    return values


def key_figures(summary: dict) -> str:
    """The lane change's line of the events table."""
    return (
        f"r {number(summary.get('max_yaw_rate_deg_per_s'), '{:.1f}')} deg/s, "
        f"beta {number(summary.get('max_side_slip_deg'), '{:.2f}')} deg, "
        f"offset {number(summary.get('max_path_offset_m'), '{:.2f}')} m, "
        f"cones {number(summary.get('min_cone_margin_m'), '{:+.2f}')} m"
    )


def write_plots(outcome: Outcome, folder: Path, procedure: LaneChange) -> list[Path]:
    """``lane_change.png`` (the track through the lanes, the cones) and
    ``lane_change_time.png`` (inputs and response against time)."""
    trace = outcome.channels.get("driver_trace")
    if trace is None:
        return []
    figure, (axis,) = plots.new_figure(1, height=3.0)
    width = outcome.summary["car_width_m"]
    for _, start, end, rule in procedure.sections():
        if rule is None:
            continue
        half = 0.5 * (rule[0] * width + rule[1])
        centre = float(procedure.lane_centre_m(0.5 * (start + end)))
        for edge in (centre - half, centre + half):
            axis.plot([start, end], [edge, edge], "o-", color="C3", ms=3, lw=0.6)
    x = np.linspace(0.0, procedure.length_m, 400)
    axis.plot(x, procedure.lane_centre_m(x), "k--", lw=0.8, label="driving line")
    axis.plot(trace["x_m"], trace["y_m"], "C0-", lw=1.2, label="car (centre of mass)")
    axis.set(xlabel="x [m]", ylabel="y [m]", title="Double lane change: track and cones")
    axis.legend(fontsize=8)
    axis.grid(True, alpha=0.3)
    files = [plots.save_figure(figure, Path(folder) / "lane_change.png")]
    return files + bend.motion_plot(outcome, folder, "lane_change_time.png",
                                    "Double lane change")  # fmt: skip


EVENT = EventDefinition(
    name=NAME,
    title="double lane change: peak yaw rate, side-slip, offset",
    procedure=LaneChange,
    analysis=figures,
    verdict=judge,
    key_figures=key_figures,
    plots=write_plots,
    plot_arguments=lambda run: {"procedure": run.procedure},
    progress_line=lambda p: f"lane change: {p.speed_kph:g} km/h",
    order=120,
)
