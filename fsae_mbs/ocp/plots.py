"""Plots of a minimum-lap-time solution (matplotlib, PNG files).

Frame: the track's ground frame for the racing line (x, y in m); arc length s (m) along
the centreline for the traces. Units at the edges: km/h, deg, kN.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fsae_mbs.figures import pyplot, save
from fsae_mbs.ocp.car import CORNER_KEYS
from fsae_mbs.units import KPH

#: File names written by :func:`write_plots`.
PLOT_FILES = ("racing_line.png", "speed.png", "controls.png", "normal_loads.png")


def write_plots(result, track, out_dir: str | Path, quasi_static=None) -> list[Path]:
    """Write the racing line, speed trace, controls and normal loads as PNG files.

    Parameters
    ----------
    result : OcpResult
    track : Track
        The track the result belongs to (edges drawn from its widths).
    out_dir : path-like
        Folder (created if missing).
    quasi_static : LapResult, optional
        The quasi-static lap on the centreline, drawn on the speed trace.

    Returns
    -------
    list of Path
        The files written.
    """
    plt = pyplot()

    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    painters = (_racing_line, _speed, _controls, _normal_loads)
    written = []
    for name, paint in zip(PLOT_FILES, painters, strict=True):
        figure = plt.figure(figsize=(9, 6))
        paint(figure, result, track, quasi_static)
        figure.tight_layout()
        written.append(save(figure, folder / name))
    return written


def write_outcome_plots(result, track, quasi_static, outcome, folder) -> list[Path]:
    """The plot writer of an OCP :class:`~fsae_mbs.result.Outcome` (``run_ocp`` binds the
    first three arguments with :func:`functools.partial`; ``outcome`` is not read)."""
    return write_plots(result, track, folder, quasi_static)


def _title(result) -> str:
    time = result.lap_time_s if result.success else result.best_iterate_lap_time_s
    state = "" if result.success else f" (NOT OPTIMAL: {result.solver_status})"
    return f"lap {time:.3f} s{state}"


def _racing_line(figure, result, track, _):
    axes = figure.add_subplot()
    s = np.append(track.s_m, track.s_m[:1]) if track.closed else track.s_m
    x, y = track.position_at(s)
    heading = track.heading_at(s)
    normal = np.column_stack([-np.sin(heading), np.cos(heading)])
    left = track.interpolate(s, track.width_left_m)
    right = track.interpolate(s, track.width_right_m)
    axes.plot(x, y, "k--", lw=0.6, label="centreline")
    axes.plot(x + left * normal[:, 0], y + left * normal[:, 1], "k-", lw=1.0)
    axes.plot(x - right * normal[:, 0], y - right * normal[:, 1], "k-", lw=1.0)
    points = axes.scatter(result.x_m, result.y_m, c=result.speed_m_per_s / KPH, s=6, cmap="viridis")
    figure.colorbar(points, ax=axes, label="speed, km/h")
    axes.set_aspect("equal")
    axes.set_xlabel("x, m")
    axes.set_ylabel("y, m")
    axes.set_title(f"racing line, {_title(result)}")
    axes.legend(loc="best")


def _speed(figure, result, _, quasi_static):
    axes = figure.add_subplot()
    axes.plot(result.s_m, result.speed_m_per_s / KPH, label=f"optimal control ({_title(result)})")
    if quasi_static is not None:
        axes.plot(
            quasi_static.s_m,
            quasi_static.speed_m_per_s / KPH,
            "--",
            label=f"quasi-static, centreline (lap {quasi_static.lap_time_s:.3f} s)",
        )
    axes.set_xlabel("distance along the centreline, m")
    axes.set_ylabel("speed, km/h")
    axes.grid(True, alpha=0.3)
    axes.legend(loc="best")


def _controls(figure, result, *_):
    steer, force, slip = figure.subplots(3, 1, sharex=True)
    steer.plot(result.s_m, np.degrees(result.controls["delta"]))
    steer.set_ylabel("front steer, deg")
    force.plot(result.s_m, result.channels["drive_force"] / 1e3, label="drive")
    force.plot(result.s_m, -result.channels["brake_force"] / 1e3, label="brake")
    force.plot(result.s_m, result.channels["drive_limit"] / 1e3, ":", label="drive limit")
    force.set_ylabel("force, kN")
    force.legend(loc="best")
    slip.plot(result.s_m, result.controls["kappa_f"], label="front axle")
    slip.plot(result.s_m, result.controls["kappa_r"], label="rear axle")
    slip.set_ylabel("slip ratio, -")
    slip.set_xlabel("distance along the centreline, m")
    slip.legend(loc="best")
    for axes in (steer, force, slip):
        axes.grid(True, alpha=0.3)
    steer.set_title(f"controls, {_title(result)}")


def _normal_loads(figure, result, *_):
    axes = figure.add_subplot()
    for code in CORNER_KEYS:
        axes.plot(result.s_m, result.controls[f"fz_{code}"], label=code)
    axes.set_xlabel("distance along the centreline, m")
    axes.set_ylabel("normal load, N")
    axes.grid(True, alpha=0.3)
    axes.legend(loc="best")
    axes.set_title(f"normal loads, {_title(result)}")
