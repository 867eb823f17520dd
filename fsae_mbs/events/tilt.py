"""Tilt test (docs/procedures.md, Tilt test): the car at rest on a platform tilting about its
x axis; every tyre's normal force against platform angle.

The platform tilts so that the car's left side rises (the left wheels are uphill). Passes
when every tyre's load stays above the procedure's minimum up to the final angle.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fsae_mbs.drivers import Constant, Event, MiniEvent, Road, WheelLiftAbort, time_over
from fsae_mbs.events import analysis, plots
from fsae_mbs.events import channels as ch
from fsae_mbs.events.definition import EventDefinition
from fsae_mbs.events.formatting import number, per_item
from fsae_mbs.events.procedure import road_friction
from fsae_mbs.events.runner import EventRun, Verdict
from fsae_mbs.mbs.road import TiltingPlatform
from fsae_mbs.result import Outcome
from fsae_mbs.units import G


@dataclass(frozen=True)
class TiltTest:
    """Car at rest on a platform tilting about its x axis, 1 deg/s to 60 deg."""

    rate_deg_per_s: float = 1.0
    max_angle_deg: float = 60.0
    settle_s: float = 0.5  #: at rest on the level platform before it starts to tilt (the
    #: model's start from its static solution rings for about 0.2 s)
    #: the platform gets to its rate and back to rest over this time (an instant stop
    #: jolts the car: the lowest load then depends on the integration step)
    ramp_s: float = 1.0
    hold_s: float = 0.5  #: at rest at the final angle before the test ends
    min_normal_force_n: float = 0.0  #: pass if every tyre's load stays above this
    road_friction: float | None = None  #: None: the vehicle's road

    def quick(self) -> TiltTest:
        return dataclasses.replace(self, rate_deg_per_s=5.0)

    @property
    def duration_s(self) -> float:
        return self.settle_s + self.max_angle_deg / self.rate_deg_per_s + self.ramp_s + self.hold_s

    @property
    def end_time_s(self) -> float:
        """How long the model may run, s."""
        return self.duration_s + 0.2

    @property
    def platform(self) -> TiltingPlatform:
        """The platform's motion (the road of the run)."""
        return TiltingPlatform(**self._platform_parameters())

    def _platform_parameters(self) -> dict:
        return {
            "rate_rad_per_s": math.radians(self.rate_deg_per_s),
            "max_angle_rad": math.radians(self.max_angle_deg),
            "start_time_s": self.settle_s,
            "ramp_s": self.ramp_s,
        }

    def event(self, vehicle=None) -> Event:
        road = Road(
            "tilt",
            friction_scale=road_friction(self, vehicle),
            parameters=self._platform_parameters(),
        )
        hold = MiniEvent(
            "tilt",
            (time_over(self.duration_s),),
            steering=Constant(0.0),
            throttle=Constant(0.0),
            brake=Constant(1.0),
            clutch=Constant(1.0),
            gear=Constant(0),
            max_duration_s=self.duration_s + 1.0,
        )
        return Event(
            "tilt", (hold,), aborts=(WheelLiftAbort(self.min_normal_force_n),), road=road,
            initial_gear=0, description="tilt table: normal forces against platform angle",
        )  # fmt: skip


def figures(run: EventRun) -> dict:
    """Each tyre's lowest normal force and the angle of the lowest, the error of their sum
    against the weight's component normal to the platform, the lift angle ({} without
    normal-force channels)."""
    output, procedure = run.output, run.procedure
    forces = normal_forces(output.channels)
    if forces is None:
        return {}
    time_s = output.channel(ch.TIME)
    angle = platform_angle_deg(output.channels, procedure)
    values = analysis.tilt_summary(angle, forces, procedure.min_normal_force_n)
    values.pop("passed")  # the verdict's
    total = sum(forces.values())
    weight_n = run.vehicle.mass.total_mass_kg * G
    weight = weight_n * np.cos(np.radians(angle))
    settled = time_s > procedure.settle_s
    error = np.abs(total - weight)[settled]
    values["max_fz_sum_error_n"] = float(error.max()) if error.size else None
    values["weight_n"] = float(weight_n)
    # the event's one abort is the wheel lift (its mini-event ends on time otherwise)
    outcome = output.driver.outcome
    lifted = bool(outcome and not outcome.completed)
    values["lift_angle_deg"] = float(angle[-1]) if lifted else None
    return values


def judge(verdict: Verdict, summary: dict, run: EventRun) -> Verdict:
    """Error without normal forces; failed when a tyre's load fell to the minimum."""
    if normal_forces(run.output.channels) is None:
        verdict.error("the model gave no normal-force channels")
        return verdict
    minimum = run.procedure.min_normal_force_n
    if not all(value > minimum for value in summary["min_fz_n"].values()):
        verdict.fail(f"{summary['lowest_wheel']} unloaded at {summary['angle_deg_at_min']:.1f} deg")
    return verdict


def normal_forces(model) -> dict[str, np.ndarray] | None:
    """Each tyre's normal force channel, N; None when the model gives not all of them."""
    if model is None or ch.TIME not in model:
        return None
    if not all(name in model for name in ch.NORMAL_FORCE.values()):
        return None
    return {code: model[name] for code, name in ch.NORMAL_FORCE.items()}


def platform_angle_deg(model, procedure: TiltTest) -> np.ndarray:
    """The platform angle at each model sample: the model's channel, else the procedure's
    platform motion (level for ``settle_s``, then ``rate_deg_per_s`` up to
    ``max_angle_deg``, ramped over ``ramp_s``), deg."""
    if ch.ROAD_TILT_DEG in model:
        return model[ch.ROAD_TILT_DEG]
    platform = procedure.platform
    angle = np.degrees([platform.angle(t) for t in model[ch.TIME].tolist()])
    return np.round(angle, 9)  # 60 deg, not the 59.99999999999999 of its radians


def key_figures(summary: dict) -> str:
    """The tilt's line of the events table."""
    return (
        per_item("min Fz", summary.get("min_fz_n"), "{:.0f} N")
        + f" at {number(summary.get('angle_deg_at_min'), '{:.1f}')} deg"
    )


def write_plots(outcome: Outcome, folder: Path, procedure: TiltTest) -> list[Path]:
    """``normal_forces.png``: each tyre's normal force against platform angle."""
    model = outcome.channels.get("result")
    forces = normal_forces(model)
    if forces is None:
        return []
    angle = platform_angle_deg(model, procedure)
    return [tilt_plot(angle, forces, Path(folder) / "normal_forces.png")]


def tilt_plot(angle_deg, normal_forces_n: Mapping[str, np.ndarray], file: Path) -> Path:
    """Each tyre's normal force against platform angle."""
    figure, (axis,) = plots.new_figure()
    for code, fz in normal_forces_n.items():
        axis.plot(angle_deg, fz, plots.CORNER_STYLE.get(code, "-"), label=code)
    axis.axhline(0.0, color="k", lw=0.8)
    axis.set(xlabel="platform angle [deg]", ylabel="normal force [N]", title="Tilt test")
    axis.legend()
    axis.grid(True, alpha=0.3)
    return plots.save_figure(figure, file)


EVENT = EventDefinition(
    name="tilt",
    title="tilt table: normal forces against platform angle",
    procedure=TiltTest,
    analysis=figures,
    verdict=judge,
    key_figures=key_figures,
    plots=write_plots,
    plot_arguments=lambda run: {"procedure": run.procedure},
    progress_line=lambda p: (
        f"tilt: platform to {p.max_angle_deg:g} deg at {p.rate_deg_per_s:g} deg/s"
    ),
    suite="fsae",
    order=10,
)
