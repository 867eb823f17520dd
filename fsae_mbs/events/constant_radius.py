"""Constant-radius test (docs/procedures.md, Constant-radius test; the ISO 4138
constant-radius method): the car follows a circle of fixed radius while its speed rises
slowly, and quasi-steady points are taken in time bins along the run.

On a constant radius the kinematic steer l / R stays constant, so the understeer gradient
is the slope of the steer angle against lateral acceleration directly,
K_us = d(delta) / d(a_y / g). The steer angle is the ISO one, steering-wheel angle x the
overall steering ratio tau_s (from the Ackermann test, which the registry passes; else
the geometric estimate); the fit subtracts the kinematic steer l r / v of each bin, which
takes up a small drift of the radius. The run ends at the limit (the car leaves the
circle) or at the end speed; either is a result when enough bins are steady.

The path follower steers (a left-hand circle, a_y > 0); the speed controller's reference
ramps from the start speed at the procedure's rate (its tuning is the event's).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fsae_mbs.drivers import (
    Constant,
    DriverTuning,
    EndCondition,
    Event,
    LeftPathAbort,
    Machine,
    MiniEvent,
    Road,
    Segment,
    SpeedControllerTuning,
    SpinAbort,
    steering_ratio_estimate,
    time_over,
)
from fsae_mbs.drivers import Path as DrivingLine
from fsae_mbs.events import channels as ch
from fsae_mbs.events import plots
from fsae_mbs.events import steady_state_analysis as understeer
from fsae_mbs.events.definition import EventDefinition, Input
from fsae_mbs.events.formatting import number
from fsae_mbs.events.procedure import road_friction, select_gear
from fsae_mbs.events.runner import EventRun, Verdict
from fsae_mbs.result import Outcome, Status
from fsae_mbs.units import KPH, G

#: Model channels averaged per bin where the model gives them (per corner where templated).
CORNER_CHANNELS = ("steer_{}_deg", "slip_angle_{}_deg", "fz_{}_n", "camber_{}_deg")
OTHER_CHANNELS = {"roll_deg": ch.ROLL_DEG, "rack_mm": "rack_travel_mm"}


@dataclass(frozen=True)
class ConstantRadiusTest:
    """Radius 15 m, speed from 15 km/h rising at 0.25 m/s^2 to 65 km/h or the car's limit.

    At 0.25 m/s^2 the lateral acceleration rises by about 0.04 g per second near 1 g on
    15 m: slow against the car's yaw response (tenths of a second), so each one-second
    bin is a quasi-steady state.
    """

    radius_m: float = 15.0
    start_speed_kph: float = 15.0
    end_speed_kph: float = 65.0  #: above an FSAE car's limit on 15 m: the limit ends the run
    ramp_rate_m_per_s2: float = 0.25
    settle_s: float = 3.0  #: at the start speed before the ramp
    bin_s: float = 1.0
    max_bin_offset_m: float = 0.5  #: bins further off the circle are not steady states
    max_offset_m: float = 1.5  #: the car has left the circle: the run ends
    max_side_slip_deg: float = 12.0
    road_friction: float | None = None  #: None: the vehicle's road
    gear: int | None = None  #: None: the lowest gear that covers the end speed

    def quick(self) -> ConstantRadiusTest:
        return dataclasses.replace(self, ramp_rate_m_per_s2=0.6, settle_s=1.5, bin_s=0.6)

    @property
    def ramp_time_s(self) -> float:
        """Longest ramp from the start to the end speed, s."""
        return (self.end_speed_kph - self.start_speed_kph) * KPH / self.ramp_rate_m_per_s2

    @property
    def end_time_s(self) -> float:
        """How long the model may run, s."""
        return self.settle_s + self.ramp_time_s + 6.0

    def path(self) -> DrivingLine:
        """A short straight onto the circle, then enough laps for the whole ramp."""
        speed = self.end_speed_kph * KPH
        arc = speed * self.end_time_s + 10.0
        segments = [Segment.straight(2.0), Segment.arc(self.radius_m, arc / self.radius_m)]
        return DrivingLine.from_segments(segments, spacing_m=0.1, name="constant-radius circle")

    def tuning(self) -> DriverTuning:
        """The drivers' tuning with the speed reference ramping at the procedure's rate."""
        return DriverTuning(
            speed=SpeedControllerTuning(reference_rate_m_per_s2=self.ramp_rate_m_per_s2)
        )

    def event(self, vehicle) -> Event:
        start, end = self.start_speed_kph * KPH, self.end_speed_kph * KPH
        gear = self.gear or select_gear(vehicle.powertrain, end, max_fraction=0.95)
        held = dict(steering=Machine(), clutch=Constant(0.0), gear=Constant(gear))
        settle = MiniEvent(
            "settle",
            (time_over(self.settle_s),),
            throttle=Machine(start),
            brake=Machine(start),
            **held,
            max_duration_s=self.settle_s + 1.0,
        )
        ramp = MiniEvent(
            "ramp",
            (EndCondition("speed_m_per_s", ">", end),),
            throttle=Machine(end),
            brake=Machine(end),
            **held,
            max_duration_s=self.ramp_time_s + 5.0,
        )
        return Event(
            "constant-radius",
            (settle, ramp),
            path=self.path(),
            aborts=(LeftPathAbort(self.max_offset_m), SpinAbort(self.max_side_slip_deg)),
            initial_speed_m_per_s=start,
            initial_gear=gear,
            road=Road(friction_scale=road_friction(self, vehicle)),
            description=f"R = {self.radius_m:g} m, speed rising at "
            f"{self.ramp_rate_m_per_s2:g} m/s^2 from {self.start_speed_kph:g} km/h",
        )


def figures(run: EventRun) -> dict:
    """The quasi-steady bins and the understeer gradient through them.

    The run option ``tau_s`` is the overall steering ratio road-wheel / steering-wheel
    angle (None: the geometric estimate of the steering).
    """
    procedure, vehicle = run.procedure, run.vehicle
    tau_s = run.options["tau_s"] or steering_ratio_estimate(vehicle)
    points = steady_bins(run.output, procedure)
    values = {"radius_m": procedure.radius_m, "tau_s": tau_s, "points": points}
    # the highest quasi-steady a_y (the raw trace's peak holds the transient at the limit)
    values["max_lat_acc_g"] = max((p["lat_acc_g"] for p in points), default=None)
    values.update(understeer.point_gradients(points, vehicle.wheelbase_m, tau_s))
    return values


def judge(verdict: Verdict, summary: dict, run: EventRun) -> Verdict:
    """Passed with a gradient, also when the car left the circle at its limit."""
    gradient = summary["k_us_rad_per_g"]
    if gradient is None:
        verdict.fail(f"only {len(summary['points'])} steady bin(s): no gradient")
    outcome = run.output.driver.outcome
    if outcome is not None and not outcome.completed:
        # the car left the circle at its limit: the test's normal end
        status = Status.PASSED if gradient is not None else verdict.status
        return Verdict(status, f"ended at the limit ({verdict.reason})")
    return verdict


def steady_bins(output, procedure: ConstantRadiusTest) -> list[dict]:
    """Means over consecutive ``bin_s`` windows of the ramp (from its start to the run's
    end), each a quasi-steady point; bins off the circle by more than
    ``max_bin_offset_m`` are dropped. Model channels are added where the model has them."""
    trace = output.trace
    time_s = trace["time_s"]
    ramp = next((r for r in output.driver.log if r.name == "ramp"), None)
    if ramp is None or time_s.size < 2:
        return []
    model = _model_channels(output.channels, time_s)
    edges = np.arange(ramp.start_time_s, time_s[-1] + 1e-9, procedure.bin_s)
    points = []
    for start, end in zip(edges[:-1], edges[1:], strict=True):
        window = (time_s >= start) & (time_s < end)
        if window.sum() < 3:
            continue
        if np.max(np.abs(trace["path_offset_m"][window])) > procedure.max_bin_offset_m:
            continue
        point = {
            "time_s": float(np.mean(time_s[window])),
            "lat_acc_g": float(np.mean(trace["ay_m_per_s2"][window]) / G),
            "speed_kph": float(np.mean(trace["speed_m_per_s"][window]) / KPH),
            "yaw_rate_deg_per_s": math.degrees(np.mean(trace["yaw_rate_rad_per_s"][window])),
            "steering_wheel_deg": math.degrees(np.mean(trace["steering_wheel_rad"][window])),
            "side_slip_deg": math.degrees(np.mean(trace["side_slip_rad"][window])),
            "path_offset_m": float(np.mean(trace["path_offset_m"][window])),
        }
        point.update({key: float(np.mean(values[window])) for key, values in model.items()})
        points.append(point)
    return points


def _model_channels(channels, time_s) -> dict[str, np.ndarray]:
    """The model channels the report reads, resampled on the driver's time (those present)."""
    names = {key: name for key, name in OTHER_CHANNELS.items()}
    for template in CORNER_CHANNELS:
        names.update({template.format(code): template.format(code) for code in ch.CODES})
    found = {}
    for key, name in names.items():
        values = ch.channel_at(channels, name, time_s)
        if values is not None:
            found[key] = values
    return found


def key_figures(summary: dict) -> str:
    """The constant-radius test's line of the events table."""
    return (
        f"K_us {number(summary.get('k_us_rad_per_g'), '{:.4f}')} rad/g, "
        f"max {number(summary.get('max_lat_acc_g'), '{:.2f}')} g"
    )


def write_plots(outcome: Outcome, folder: Path) -> list[Path]:
    """``constant_radius.png``: steer, side-slip and speed of the bins against a_y."""
    points = outcome.summary["points"]
    if not points:
        return []
    tau_s = outcome.summary["tau_s"]
    ay = [p["lat_acc_g"] for p in points]
    figure, (steer, slip, speed) = plots.new_figure(3, height=2.4)
    steer.plot(ay, [tau_s * p["steering_wheel_deg"] for p in points], "C0.-")
    steer.set(ylabel="steer tau_s x SWA [deg]", title="Constant-radius test")
    slip.plot(ay, [p["side_slip_deg"] for p in points], "C1.-")
    slip.set(ylabel="side-slip [deg]")
    speed.plot(ay, [p["speed_kph"] for p in points], "C2.-")
    speed.set(ylabel="speed [km/h]", xlabel="lateral acceleration [g]")
    for axis in (steer, slip, speed):
        axis.grid(True, alpha=0.3)
    return [plots.save_figure(figure, Path(folder) / "constant_radius.png")]


EVENT = EventDefinition(
    name="constant-radius",
    title="understeer gradient K_us on R = 15 m, speed rising (ISO 4138)",
    procedure=ConstantRadiusTest,
    analysis=figures,
    verdict=judge,
    key_figures=key_figures,
    plots=write_plots,
    progress_line=lambda p: (
        f"constant-radius: R = {p.radius_m:g} m, +{p.ramp_rate_m_per_s2:g} "
        f"m/s^2 from {p.start_speed_kph:g} km/h"
    ),
    order=110,
    inputs=(Input("tau_s", "ackermann", "tau_s"),),
    options=("tau_s",),
    tuning=ConstantRadiusTest.tuning,
)
