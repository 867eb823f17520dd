"""What the manoeuvres in a steady bend share (docs/procedures.md, Steady bend): the
driving line (a straight lead-in, then a left circle), the speed of a target lateral
acceleration, the 'bend' mini-event that settles the car on the circle, the figures of
the moment a manoeuvre starts, and the time plot of the main channels.

The power on/off, braking-in-a-turn and kerb-strike events start from it. Ground frame
ISO 8855 (x forward at the start, y left); left bends (positive radius); SI inside.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from fsae_mbs.drivers import Constant, EndCondition, Machine, MiniEvent, Segment
from fsae_mbs.drivers import Path as DrivingLine
from fsae_mbs.events import analysis, plots
from fsae_mbs.events import channels as ch
from fsae_mbs.events.procedure import select_gear
from fsae_mbs.units import KPH, G


def bend_speed_m_per_s(radius_m: float, lat_acc_g: float) -> float:
    """Speed of ``lat_acc_g`` on a circle of ``radius_m``: v = sqrt(a_y R), m/s."""
    return math.sqrt(lat_acc_g * G * radius_m)


def bend_path(straight_m: float, radius_m: float, turns: float = 1.5, name: str = "bend"):
    """A straight of ``straight_m``, then a left circle of ``radius_m`` for ``turns`` laps."""
    segments = [Segment.straight(straight_m), Segment.arc(radius_m, 2.0 * math.pi * turns)]
    return DrivingLine.from_segments(segments, name=name)


def settle(procedure, vehicle, speed_m_per_s: float) -> MiniEvent:
    """The 'bend' mini-event: the path follower steers onto the circle, the speed
    controller holds ``speed_m_per_s`` in a fixed gear; it ends when the yaw rate has been
    steady within ``procedure.steady_tolerance_deg_per_s`` for ``procedure.steady_window_s``
    and ``procedure.min_settle_s`` have passed, at most ``procedure.max_settle_s``.
    """
    gear = gear_of(procedure, vehicle, speed_m_per_s)
    steady = EndCondition(
        "yaw_rate_deg_per_s", "steady", tolerance=procedure.steady_tolerance_deg_per_s,
        hold_s=procedure.steady_window_s, group="steady",
    )  # fmt: skip
    settled = EndCondition("time_s", ">", procedure.min_settle_s, group="steady")
    return MiniEvent(
        "bend", (steady, settled), steering=Machine(), throttle=Machine(speed_m_per_s),
        brake=Machine(speed_m_per_s), clutch=Constant(0.0), gear=Constant(gear),
        max_duration_s=procedure.max_settle_s,
    )  # fmt: skip


def gear_of(procedure, vehicle, speed_m_per_s: float) -> int:
    """The procedure's gear, else the lowest one with margin below the shift speed."""
    return procedure.gear or select_gear(vehicle.powertrain, speed_m_per_s)


def record(output, name: str):
    """The log record of mini-event ``name`` of a run, or None."""
    return next((r for r in output.driver.log if r.name == name), None)


def steady_figures(trace, end_time_s: float, window_s: float) -> dict:
    """Means over the ``window_s`` before ``end_time_s``: speed, lateral acceleration,
    yaw rate, side-slip and steering-wheel angle, with units in the keys."""

    def mean(key: str) -> float:
        return analysis.steady_mean(trace["time_s"], trace[key], end_time_s, window_s)

    return {
        "steady_speed_kph": mean("speed_m_per_s") / KPH,
        "steady_lat_acc_g": mean("ay_m_per_s2") / G,
        "steady_yaw_rate_deg_per_s": math.degrees(mean("yaw_rate_rad_per_s")),
        "steady_side_slip_deg": math.degrees(mean("side_slip_rad")),
        "steady_steering_wheel_deg": math.degrees(mean("steering_wheel_rad")),
    }


def change_figures(trace, prefix: str, start_s: float, after_s: float) -> dict:
    """What changes ``after_s`` after ``start_s`` (the ISO 9816 / 7975 response at
    t0 + 1 s): yaw rate and side-slip changes, the yaw-rate ratio and the deviation from
    the continued arc (positive: inside a left bend), keys prefixed ``prefix``."""
    t = trace["time_s"]
    end_s = start_s + after_s
    yaw0 = analysis.value_at(t, trace["yaw_rate_rad_per_s"], start_s)
    yaw1 = analysis.value_at(t, trace["yaw_rate_rad_per_s"], end_s)
    slip0 = analysis.value_at(t, trace["side_slip_rad"], start_s)
    slip1 = analysis.value_at(t, trace["side_slip_rad"], end_s)
    return {
        f"{prefix}_yaw_rate_change_deg_per_s": math.degrees(yaw1 - yaw0),
        f"{prefix}_yaw_rate_ratio": yaw1 / yaw0 if abs(yaw0) > 1e-6 else None,
        f"{prefix}_side_slip_change_deg": math.degrees(slip1 - slip0),
        f"{prefix}_path_deviation_m": analysis.arc_deviation_m(trace, start_s, end_s),
    }


def normal_loads(model, time_s: np.ndarray):
    """The tyres' normal forces (model channels) on ``time_s``, N; None without them."""
    return ch.channels_at(model, ch.NORMAL_FORCE, time_s)


def motion_plot(outcome, folder: Path, file_name: str, title: str, marks=(),
                loads: bool = False, speed: bool = False) -> list[Path]:  # fmt: skip
    """Steering-wheel angle, pedals, yaw rate, side-slip and lateral acceleration against
    time (the speed above them when ``speed``, the normal forces below when ``loads``),
    with the manoeuvre's moments ``marks`` (times, s) as vertical lines."""
    trace = outcome.channels.get("driver_trace")
    if trace is None:
        return []
    time_s = trace["time_s"]
    panels = {"speed [km/h]": {"": trace["speed_m_per_s"] / KPH}} if speed else {}
    panels |= {
        "steering wheel [deg]": {"": np.degrees(trace["steering_wheel_rad"])},
        "pedals [-]": {"throttle": trace["throttle"], "brake": trace["brake"]},
        "yaw rate [deg/s]": {"": np.degrees(trace["yaw_rate_rad_per_s"])},
        "side-slip [deg]": {"": np.degrees(trace["side_slip_rad"])},
        "lat. acc. [g]": {"": trace["ay_m_per_s2"] / G},
    }
    forces = normal_loads(outcome.channels.get("result"), time_s) if loads else None
    if forces is not None:
        panels["normal force [N]"] = forces
    figure, axes = plots.new_figure(len(panels), height=1.7)
    for axis, (label, series) in zip(axes, panels.items(), strict=True):
        for name, values in series.items():
            style = plots.CORNER_STYLE.get(name, "-")
            axis.plot(time_s, values, style, lw=1.0, label=name or None)
        if len(series) > 1:
            axis.legend(ncol=4, fontsize=7, loc="best")
        for mark in marks:
            if mark is not None:
                axis.axvline(mark, color="k", lw=0.6, ls=":")
        axis.set_ylabel(label, fontsize=8)
        axis.grid(True, alpha=0.3)
    axes[0].set_title(title)
    axes[-1].set_xlabel("time [s]")
    return [plots.save_figure(figure, Path(folder) / file_name)]
