"""Ackermann test (docs/procedures.md, Ackermann test): the steering ratio
tau_s = (l / R) / steering-wheel angle on a large circle driven slowly, where the tyres'
slip angles vanish and the front steer is kinematic, delta_p = l / R.

Passes when the run completes; its tau_s feeds the step-steer series (its EVENT's inputs).
"""

from __future__ import annotations

import dataclasses
import math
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
    Segment,
)
from fsae_mbs.drivers import Path as DrivingLine
from fsae_mbs.events import analysis, plots
from fsae_mbs.events import channels as ch
from fsae_mbs.events.definition import EventDefinition
from fsae_mbs.events.formatting import number
from fsae_mbs.events.procedure import road_friction
from fsae_mbs.events.runner import EventRun
from fsae_mbs.result import Outcome
from fsae_mbs.units import KPH


@dataclass(frozen=True)
class AckermannTest:
    """Constant radius 50 m at about 4 km/h: slip angles vanish, front steer = l / R.

    4 km/h is below the engine's idle speed in any gear: the speed is held by slipping the
    clutch in first gear (the idle governor drives), braking only to slow down, so that
    no brake fights the engine (that would put slip on the tyres).
    """

    radius_m: float = 50.0
    speed_kph: float = 4.0
    road_friction: float | None = None  #: None: the vehicle's road
    steady_window_s: float = 3.0
    steady_tolerance_deg: float = 0.03  #: steering-wheel spread over the window
    min_time_s: float = 15.0
    max_time_s: float = 40.0

    def quick(self) -> AckermannTest:
        return dataclasses.replace(self, steady_window_s=2.0, steady_tolerance_deg=0.05,
                                   min_time_s=10.0)  # fmt: skip

    @property
    def end_time_s(self) -> float:
        """How long the model may run, s."""
        return self.max_time_s + 1.0

    def path(self) -> DrivingLine:
        lead_in = 1.0
        arc = self.speed_kph * KPH * self.max_time_s + 10.0
        segments = [Segment.straight(lead_in), Segment.arc(self.radius_m, arc / self.radius_m)]
        return DrivingLine.from_segments(segments, spacing_m=0.05, name="ackermann circle")

    def event(self, vehicle=None) -> Event:
        speed = self.speed_kph * KPH
        steady = EndCondition(
            "steering_wheel_deg", "steady", tolerance=self.steady_tolerance_deg,
            hold_s=self.steady_window_s, group="steady",
        )  # fmt: skip
        settled = EndCondition("time_s", ">", self.min_time_s, group="steady")
        drive = MiniEvent(
            "constant radius", (steady, settled), steering=Machine(), throttle=Constant(0.0),
            brake=Machine(speed), clutch=Machine(speed), gear=Constant(1),
            max_duration_s=self.max_time_s,
        )  # fmt: skip
        return Event(
            "ackermann", (drive,), aborts=(LeftPathAbort(2.0),), path=self.path(),
            initial_speed_m_per_s=speed, initial_gear=1,
            road=Road(friction_scale=road_friction(self, vehicle)),
            description=f"steering ratio on R = {self.radius_m:g} m at {self.speed_kph:g} km/h",
        )  # fmt: skip


def figures(run: EventRun) -> dict:
    """Steady means over the run's last window: tau_s = (l / R) / steering-wheel angle, the
    radius from v / r, the road-wheel angle and tau_s from the model's steer channels."""
    output, procedure = run.output, run.procedure
    trace = output.trace
    end = trace["time_s"][-1]
    window = procedure.steady_window_s
    wheel = analysis.steady_mean(trace["time_s"], trace["steering_wheel_rad"], end, window)
    yaw_rate = analysis.steady_mean(trace["time_s"], trace["yaw_rate_rad_per_s"], end, window)
    speed = analysis.steady_mean(trace["time_s"], trace["speed_m_per_s"], end, window)
    kinematic = run.vehicle.wheelbase_m / procedure.radius_m  # delta_p = l / R
    values = {
        "steering_wheel_deg": math.degrees(wheel),
        "kinematic_steer_deg": math.degrees(kinematic),
        "tau_s": kinematic / wheel if abs(wheel) > 1e-9 else None,
        # the car's own curvature r / v as a check of the tracking
        "radius_from_yaw_rate_m": speed / yaw_rate if abs(yaw_rate) > 1e-9 else None,
    }
    steer = ch.front_steer_deg(output.channels, trace["time_s"])
    if steer is not None:
        road_wheel = analysis.steady_mean(trace["time_s"], steer, end, window)
        values["road_wheel_deg"] = road_wheel
        values["tau_s_measured"] = math.radians(road_wheel) / wheel
    values["max_path_offset_m"] = float(np.max(np.abs(trace["path_offset_m"])))
    values["speed_kph"] = speed / KPH
    return values


def key_figures(summary: dict) -> str:
    """The Ackermann test's line of the events table."""
    return f"tau_s {number(summary.get('tau_s'), '{:.4f}')}"


def write_plots(outcome: Outcome, folder: Path) -> list[Path]:
    """``ackermann.png``: steering-wheel angle, path offset and speed against time."""
    trace = outcome.channels.get("driver_trace")
    if trace is None:
        return []
    series = {
        "steering wheel [deg]": np.degrees(trace["steering_wheel_rad"]),
        "path offset [m]": trace["path_offset_m"],
        "speed [km/h]": trace["speed_m_per_s"] / KPH,
    }
    file = Path(folder) / "ackermann.png"
    return [plots.time_plot(trace["time_s"], series, file, "Ackermann steering-ratio test")]


EVENT = EventDefinition(
    name="ackermann",
    title="steering ratio tau_s on R = 50 m",
    procedure=AckermannTest,
    analysis=figures,
    key_figures=key_figures,
    plots=write_plots,
    progress_line=lambda p: f"ackermann: R = {p.radius_m:g} m at {p.speed_kph:g} km/h",
    suite="fsae",
    order=40,
)
