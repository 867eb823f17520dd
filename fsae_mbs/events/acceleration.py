"""Acceleration event (docs/procedures.md, Acceleration event): 75 m from a standing start,
automatic up-shifts, steering at zero; timed between the photocells.

Passes when the car reaches the finish line.
"""

from __future__ import annotations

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
from fsae_mbs.events import analysis, plots
from fsae_mbs.events import channels as ch
from fsae_mbs.events.definition import EventDefinition
from fsae_mbs.events.formatting import number
from fsae_mbs.events.procedure import road_friction, standing_start
from fsae_mbs.events.runner import EventRun, Verdict
from fsae_mbs.result import Outcome
from fsae_mbs.units import KPH, G

#: Moving-average window of the acceleration event's peak acceleration, s.
PEAK_WINDOW_S = 0.1
#: How long the model may run, s.
END_TIME_S = 25.0


@dataclass(frozen=True)
class AccelerationEvent:
    """75 m from rest, same road as the brake test, automatic up-shifts, steering at zero.

    Timed from a photocell ``photocell_m`` after the start line to the finish line.
    """

    length_m: float = 75.0
    photocell_m: float = 0.3
    road_friction: float | None = None  #: None: the vehicle's road
    launch_speed_rpm: float | None = None
    clutch_throttle_step_s: float = 3.0
    release_s: float = 0.1
    throttle_step_s: float = 0.5
    first_gear_end_rpm: float = 4000.0

    def quick(self) -> AccelerationEvent:
        return self

    @property
    def end_time_s(self) -> float:
        """How long the model may run, s."""
        return END_TIME_S

    def event(self, vehicle) -> Event:
        first_gear_end = EndCondition("engine_speed_rpm", ">", self.first_gear_end_rpm)
        start = standing_start(self, vehicle, "first gear", first_gear_end, 10.0)
        full = MiniEvent(
            "full acceleration",
            (EndCondition("distance_m", ">", self.length_m),),
            steering=Constant(0.0),
            throttle=Constant(1.0),
            clutch=Machine(),
            gear=Machine(),
            max_duration_s=30.0,
        )
        return Event(
            "acceleration", (*start, full), aborts=(SpinAbort(), LeftPathAbort(3.0)),
            road=Road(friction_scale=road_friction(self, vehicle)),
            description="acceleration: 75 m from a standing start",
        )  # fmt: skip


def figures(run: EventRun) -> dict:
    """The photocell time, peak accelerations, shift times, final speed and peak pitch."""
    output, procedure = run.output, run.procedure
    trace = output.trace
    elapsed = analysis.photocell_time_s(
        trace["time_s"], trace["distance_m"], procedure.photocell_m, procedure.length_m
    )
    values = {"time_s": elapsed, "photocells_m": [procedure.photocell_m, procedure.length_m]}
    # the headline peak is of the 0.1 s moving average: the raw one is clutch judder
    smooth = analysis.moving_average(trace["time_s"], trace["ax_m_per_s2"], PEAK_WINDOW_S)
    values["peak_long_acc_g"] = float(np.max(smooth) / G)
    values["peak_long_acc_raw_g"] = float(np.max(trace["ax_m_per_s2"]) / G)
    values["peak_window_s"] = PEAK_WINDOW_S
    values["shift_times_s"] = [analysis.ms(t) for t in output.driver.shift_times_s]
    values["final_speed_kph"] = float(trace["speed_m_per_s"][-1] / KPH)
    pitch = ch.channel_at(output.channels, ch.PITCH_DEG, trace["time_s"])
    values["max_pitch_deg"] = None if pitch is None else float(np.max(np.abs(pitch)))
    return values


def judge(verdict: Verdict, summary: dict, run: EventRun) -> Verdict:
    """Failed when the car did not reach the finish line."""
    if summary["time_s"] is None:
        verdict.fail(f"did not reach {run.procedure.length_m:g} m")
    return verdict


def key_figures(summary: dict) -> str:
    """The acceleration event's line of the events table."""
    return (
        f"75 m in {number(summary.get('time_s'), '{:.3f}')} s, peak "
        f"{number(summary.get('peak_long_acc_g'), '{:.2f}')} g, "
        f"shifts {len(summary.get('shift_times_s') or [])}"
    )


def write_plots(outcome: Outcome, folder: Path) -> list[Path]:
    """``acceleration.png``: distance, longitudinal acceleration and pitch against time."""
    trace = outcome.channels.get("driver_trace")
    if trace is None:
        return []
    pitch = ch.channel_at(outcome.channels.get("result"), ch.PITCH_DEG, trace["time_s"])
    file = Path(folder) / "acceleration.png"
    return [
        acceleration_plot(trace["time_s"], trace["distance_m"], trace["ax_m_per_s2"] / G, pitch,
                          outcome.summary["shift_times_s"], file)
    ]  # fmt: skip


def acceleration_plot(time_s, distance_m, long_acc_g, pitch_deg, shift_times_s,
                      file: Path) -> Path:  # fmt: skip
    """Distance, longitudinal acceleration and pitch against time, shifts marked."""
    figure, axes = plots.new_figure(3, height=2.4)
    series = [(distance_m, "distance [m]"), (long_acc_g, "long. acc. [g]"),
              (pitch_deg, "pitch [deg]")]  # fmt: skip
    for axis, (values, label) in zip(axes, series, strict=True):
        if values is not None:
            axis.plot(time_s, values, "C0-")
        for shift in shift_times_s:
            axis.axvline(shift, color="C3", lw=0.8, ls=":")
        axis.set(ylabel=label)
        axis.grid(True, alpha=0.3)
    axes[0].set_title("Acceleration event (dotted: up-shifts)")
    axes[-1].set_xlabel("time [s]")
    return plots.save_figure(figure, file)


EVENT = EventDefinition(
    name="acceleration",
    title="75 m from a standing start",
    procedure=AccelerationEvent,
    analysis=figures,
    verdict=judge,
    key_figures=key_figures,
    plots=write_plots,
    progress_line=lambda p: f"acceleration: {p.length_m:g} m from rest",
    suite="fsae",
    order=30,
)
