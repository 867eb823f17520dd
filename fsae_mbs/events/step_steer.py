"""Step-steer series (docs/procedures.md, Step-steer series): steady states at constant
speed after successive steering-wheel steps, and the understeer gradient K_us.

As the procedure says, the front steer angle of each steady state is delta_p = tau_s x
steering-wheel angle, with tau_s from the Ackermann test (the registry passes it) or,
without one, the geometric estimate: K_us then includes what the steering system gives way
under the tyres' aligning moments (compliance understeer). The gradient of the model's
front road-wheel angle channels is reported beside it (``k_us_road_wheel_rad_per_g``).
Passes with two or more steady states (a series that ends at the car's limit still gives
a gradient).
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
    Machine,
    MiniEvent,
    Road,
    SpinAbort,
    Step,
    steering_ratio_estimate,
    time_over,
)
from fsae_mbs.events import analysis, plots
from fsae_mbs.events import channels as ch
from fsae_mbs.events.definition import EventDefinition, Input
from fsae_mbs.events.formatting import number
from fsae_mbs.events.procedure import road_friction, select_gear
from fsae_mbs.events.runner import EventRun, Verdict
from fsae_mbs.events.understeer import understeer_by_steering_wheel
from fsae_mbs.result import Outcome, Status
from fsae_mbs.units import KPH, G

#: The gradient's figures, None until two steady states give them.
FIT_KEYS = (
    "k_us_rad_per_g", "slope_rad_per_g", "intercept_rad", "beta_gradient_deg_per_g",
    "linear_limit_g", "k_us_road_wheel_rad_per_g", "slope_road_wheel_rad_per_g",
)  # fmt: skip


@dataclass(frozen=True)
class StepSteerSeries:
    """Constant speed 50 km/h, ten steering-wheel steps of 4 deg, each held until steady."""

    speed_kph: float = 50.0
    step_deg: float = 4.0
    steps: int = 10
    step_time_s: float = 0.2  #: duration of each steering transition
    steady_window_s: float = 1.0
    steady_tolerance_deg_per_s: float = 0.3  #: yaw-rate spread over the window
    min_time_s: float = 2.0
    max_time_s: float = 8.0
    lead_in_s: float = 1.0  #: straight running at speed before the first step
    road_friction: float | None = None  #: None: the vehicle's road
    gear: int | None = None
    max_side_slip_deg: float = 15.0  #: the car has left the linear range for good: stop

    def quick(self) -> StepSteerSeries:
        return dataclasses.replace(self, steps=5, steady_window_s=0.6, min_time_s=1.2,
                                   lead_in_s=0.5)  # fmt: skip

    @property
    def end_time_s(self) -> float:
        """How long the model may run, s."""
        return self.lead_in_s + self.steps * self.max_time_s + 1.0

    def event(self, vehicle) -> Event:
        speed = self.speed_kph * KPH
        gear = self.gear or select_gear(vehicle.powertrain, speed)
        held = dict(throttle=Machine(speed), brake=Machine(speed), clutch=Constant(0.0),
                    gear=Constant(gear))  # fmt: skip
        minis = [
            MiniEvent("straight", (time_over(self.lead_in_s),), steering=Constant(0.0), **held)
        ]
        for index in range(1, self.steps + 1):
            steady = EndCondition(
                "yaw_rate_deg_per_s", "steady", tolerance=self.steady_tolerance_deg_per_s,
                hold_s=self.steady_window_s, group="steady",
            )  # fmt: skip
            settled = EndCondition("time_s", ">", self.min_time_s, group="steady")
            minis.append(
                MiniEvent(
                    f"step {index}",
                    (steady, settled, time_over(self.max_time_s)),
                    steering=Step(math.radians(self.step_deg), self.step_time_s, relative=True),
                    **held,
                    max_duration_s=self.max_time_s + 1.0,
                )  # fmt: skip
            )
        return Event(
            "step-steer", tuple(minis), aborts=(SpinAbort(self.max_side_slip_deg),),
            initial_speed_m_per_s=speed, initial_gear=gear,
            road=Road(friction_scale=road_friction(self, vehicle)),
            description=f"{self.steps} steering steps of {self.step_deg:g} deg at "
            f"{self.speed_kph:g} km/h",
        )  # fmt: skip


def figures(run: EventRun) -> dict:
    """The steady states that close the steps and the understeer gradient through them.

    The run option ``tau_s`` is the steering ratio of the Ackermann test, for delta_p =
    tau_s x steering-wheel angle (None: the geometric estimate).
    """
    output, procedure, vehicle = run.output, run.procedure, run.vehicle
    trace = output.trace
    time_s = trace["time_s"]
    tau_s = run.options["tau_s"]
    origin = "Ackermann test" if tau_s else "geometric estimate"
    tau_s = tau_s or steering_ratio_estimate(vehicle)
    front_steer = ch.front_steer_deg(output.channels, time_s)
    road_wheel = None if front_steer is None else np.radians(front_steer)
    torque = ch.channel_at(output.channels, "steering_wheel_torque_nm", time_s)
    points, torques = [], []
    for record in output.driver.log:
        if not record.name.startswith("step") or record.end_time_s is None:
            continue
        spread = analysis.steady_spread(
            time_s, trace["yaw_rate_rad_per_s"], record.end_time_s, procedure.steady_window_s
        )
        if math.degrees(spread) > procedure.steady_tolerance_deg_per_s:
            continue  # ended on its time limit or by an abort, not in a steady state
        points.append(_steady_point(trace, road_wheel, record.end_time_s, procedure))
        held = None if torque is None else analysis.steady_mean(
            time_s, torque, record.end_time_s, procedure.steady_window_s)  # fmt: skip
        torques.append(held)
    values = {
        "steer_source": f"tau_s = {tau_s:.4f} x steering-wheel angle ({origin})",
        "tau_s": float(tau_s),
        "points": [
            {**_point_summary(p, tau_s), "steering_wheel_torque_nm": held}
            for p, held in zip(points, torques, strict=True)
        ],
        **dict.fromkeys(FIT_KEYS),
        "tau_s_road_wheel": None,
    }
    if len(points) >= 2:
        fit = _gradients(points, tau_s, vehicle.wheelbase_m, road_wheel is not None)
        values.update({key: fit[key] for key in FIT_KEYS})
        values["linear_points"] = fit["linear_points"]
        values["fit_speed_kph"] = fit["speed_m_per_s"] / KPH
        if road_wheel is not None:
            ratios = [p.steer_rad / p.steering_wheel_rad for p in points]
            values["tau_s_road_wheel"] = float(np.mean(ratios))
    return values


def judge(verdict: Verdict, summary: dict, run: EventRun) -> Verdict:
    """Passed with two or more steady states, also when the series ends at the car's limit
    (the reason says how many steps were steady)."""
    steady, steps = len(summary["points"]), run.procedure.steps
    if steady < 2:
        verdict.fail(f"only {steady} steady state(s): no gradient")
    if steady < steps and verdict.passed:
        verdict.reason = f"{steady} of {steps} steps steady"
    outcome = run.output.driver.outcome
    if outcome is None or not outcome.completed:
        # the series ends at the limit: still a result
        status = Status.PASSED if steady >= 2 else verdict.status
        return Verdict(status, f"stopped after {steady} steady steps: {verdict.reason}")
    return verdict


def _gradients(points, tau_s: float, wheelbase_m: float, with_road_wheel: bool) -> dict:
    """K_us by steering wheel (tau_s x its angle) and, with road-wheel angles, by road wheel."""
    return understeer_by_steering_wheel(
        [p.steering_wheel_rad for p in points],
        [p.lat_acc_m_per_s2 for p in points],
        [p.speed_m_per_s for p in points],
        tau_s,
        wheelbase_m,
        road_wheel_rad=[p.steer_rad for p in points] if with_road_wheel else None,
        side_slip_rad=[p.side_slip_rad for p in points],
    )


def _steady_point(trace, road_wheel, end_time_s: float, procedure) -> analysis.SteadyPoint:
    """Means over the steady window that closes a step (``steer_rad``: the road-wheel angle,
    NaN without road-wheel channels)."""

    def mean(values):
        return analysis.steady_mean(trace["time_s"], values, end_time_s, procedure.steady_window_s)

    return analysis.SteadyPoint(
        steering_wheel_rad=mean(trace["steering_wheel_rad"]),
        steer_rad=math.nan if road_wheel is None else mean(road_wheel),
        lat_acc_m_per_s2=mean(trace["ay_m_per_s2"]),
        side_slip_rad=mean(trace["side_slip_rad"]),
        speed_m_per_s=mean(trace["speed_m_per_s"]),
        yaw_rate_rad_per_s=mean(trace["yaw_rate_rad_per_s"]),
    )


def _point_summary(point: analysis.SteadyPoint, tau_s: float) -> dict:
    """A steady point for the summary: ``steer_deg`` is the procedure's delta_p = tau_s x
    steering-wheel angle, ``road_wheel_deg`` the model's (None without its channels)."""
    return {
        "steering_wheel_deg": math.degrees(point.steering_wheel_rad),
        "steer_deg": math.degrees(tau_s * point.steering_wheel_rad),
        "road_wheel_deg": None if math.isnan(point.steer_rad) else math.degrees(point.steer_rad),
        "lat_acc_g": point.lat_acc_m_per_s2 / G,
        "side_slip_deg": math.degrees(point.side_slip_rad),
        "speed_kph": point.speed_m_per_s / KPH,
        "yaw_rate_deg_per_s": math.degrees(point.yaw_rate_rad_per_s),
    }


def key_figures(summary: dict) -> str:
    """The step-steer series' line of the events table."""
    return (
        f"K_us {number(summary.get('k_us_rad_per_g'), '{:.4f}')} rad/g by steering wheel, "
        f"{number(summary.get('k_us_road_wheel_rad_per_g'), '{:.4f}')} by road wheel, "
        f"{len(summary.get('points') or [])} points"
    )


def write_plots(outcome: Outcome, folder: Path) -> list[Path]:
    """``steer_vs_lateral_acceleration.png``: the steady states and the linear fit."""
    summary = outcome.summary
    points = summary["points"]
    if not points:
        return []
    slope = summary["slope_rad_per_g"]
    intercept = summary["intercept_rad"]
    figure = step_steer_plot(
        [p["lat_acc_g"] for p in points],
        [p["steer_deg"] for p in points],
        [p["side_slip_deg"] for p in points],
        None if slope is None else math.degrees(slope),
        Path(folder) / "steer_vs_lateral_acceleration.png",
        fit_intercept_deg=0.0 if intercept is None else math.degrees(intercept),
    )
    return [figure]


def step_steer_plot(lat_acc_g, steer_deg, side_slip_deg, fit_slope_deg_per_g, file: Path,
                    fit_intercept_deg: float = 0.0) -> Path:  # fmt: skip
    """Steady-state front steer (tau_s x steering-wheel angle) and side-slip against lateral
    acceleration."""
    figure, (steer_axis, slip_axis) = plots.new_figure(2)
    lat_acc_g = np.asarray(lat_acc_g)
    steer_axis.plot(lat_acc_g, steer_deg, "C0o-", label="steady states")
    if fit_slope_deg_per_g is not None and lat_acc_g.size:
        line = np.linspace(0.0, lat_acc_g.max(), 20)
        fit = fit_intercept_deg + fit_slope_deg_per_g * line
        steer_axis.plot(line, fit, "k--", label="linear fit")
    steer_axis.set(xlabel="lateral acceleration [g]", ylabel="front steer angle [deg]",
                   title="Step-steer series")  # fmt: skip
    slip_axis.plot(lat_acc_g, side_slip_deg, "C1o-")
    slip_axis.set(xlabel="lateral acceleration [g]", ylabel="side-slip [deg]")
    for axis in (steer_axis, slip_axis):
        axis.grid(True, alpha=0.3)
    steer_axis.legend()
    return plots.save_figure(figure, file)


EVENT = EventDefinition(
    name="step-steer",
    title="understeer gradient K_us at 50 km/h",
    procedure=StepSteerSeries,
    analysis=figures,
    verdict=judge,
    key_figures=key_figures,
    plots=write_plots,
    progress_line=lambda p: f"step-steer: {p.steps} x {p.step_deg:g} deg at {p.speed_kph:g} km/h",
    suite="fsae",
    order=60,
    inputs=(Input("tau_s", "ackermann", "tau_s"),),
    options=("tau_s",),
)
