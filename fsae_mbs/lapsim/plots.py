"""Plots of a quasi-static lap: speed trace, g-g diagram, track map, tyre loads and camber.

Frame: distance along the track; accelerations in ISO 8855 vehicle axes (ay > 0 left),
shown in g; the map in the track's ground frame. Matplotlib (Agg backend, files only).
The plots draw from the lap's channel sets (:func:`fsae_mbs.lapsim.channels.lap_channels` and
:func:`~fsae_mbs.lapsim.channels.gg_boundaries`), so an :class:`~fsae_mbs.result.Outcome`
re-plots without the lap model.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fsae_mbs.figures import pyplot, save
from fsae_mbs.lapsim.channels import gg_boundaries, lap_channels
from fsae_mbs.units import KPH, G
from fsae_mbs.vehicle import CORNER_CODES, CORNERS


def write_lap_plots(outcome, folder: str | Path) -> list[Path]:
    """The plot writer of a lap :class:`~fsae_mbs.result.Outcome` (from ``run_lap``).

    Returns
    -------
    list of Path
        The PNG files written into ``folder``.
    """
    return _write(outcome.channels["lap"], outcome.channels["gg_envelope"], folder)


def plot_lap(result, out_dir: str | Path) -> list[Path]:
    """Write the plots of a :class:`~fsae_mbs.lapsim.lap.LapResult` as PNG files into
    ``out_dir`` (created if needed); returns the files written."""
    return _write(lap_channels(result), gg_boundaries(result), out_dir)


def _write(lap, gg, out_dir) -> list[Path]:
    plt = pyplot()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    stem = _safe(lap.metadata["track"])
    written = []
    for name, draw in (
        ("speed", _speed),
        ("gg", _gg),
        ("map", _map),
        ("tyres", _tyres),
    ):
        written.append(save(draw(plt, lap, gg), out / f"{stem}_{name}.png"))
    return written


def _speed(plt, lap, _):
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    s, speed = lap["s_m"], lap["speed_m_per_s"]
    top.plot(s, speed / KPH, label="speed")
    limit = np.minimum(lap["cornering_limit_m_per_s"], speed.max() * 1.3)
    top.plot(s, limit / KPH, lw=0.6, ls="--", label="cornering limit")
    for edge in lap.metadata["sector_edges_m"][1:-1]:
        top.axvline(edge, color="grey", lw=0.5)
    top.set_ylabel("speed (km/h)")
    meta = lap.metadata
    top.set_title(f"{meta['vehicle']} on {meta['track']}: {meta['lap_time_s']:.3f} s")
    top.legend(loc="lower right")
    bottom.plot(s, lap["ax_m_per_s2"] / G, label="ax")
    bottom.plot(s, lap["ay_m_per_s2"] / G, label="ay")
    bottom.set_xlabel("distance (m)")
    bottom.set_ylabel("acceleration (g)")
    bottom.legend(loc="lower right")
    figure.tight_layout()
    return figure


def _gg(plt, lap, gg):
    figure, axes = plt.subplots(figsize=(7.5, 5.5))
    for i, speed in enumerate(gg.metadata["speeds_m_per_s"]):
        ay, ax = gg[f"ay_{i}_m_per_s2"], gg[f"ax_{i}_m_per_s2"]
        axes.plot(ay / G, ax / G, lw=0.8, label=f"envelope {speed / KPH:.0f} km/h")
    points = axes.scatter(
        lap["ay_m_per_s2"] / G,
        lap["ax_m_per_s2"] / G,
        s=3,
        c=lap["speed_m_per_s"] / KPH,
        cmap="viridis",
    )
    axes.set_xlabel("lateral acceleration (g, + left)")
    axes.set_ylabel("longitudinal acceleration (g)")
    axes.set_aspect("equal")
    _speed_bar(figure, axes, points)
    axes.legend(loc="lower left", fontsize=7)
    axes.set_title("g-g diagram")
    figure.tight_layout()
    return figure


def _map(plt, lap, _):
    figure, axes = plt.subplots(figsize=(7, 6))
    points = axes.scatter(
        lap["x_m"],
        lap["y_m"],
        s=4,
        c=lap["speed_m_per_s"] / KPH,
        cmap="plasma",
    )
    axes.plot(lap["x_m"][:1], lap["y_m"][:1], "k>", ms=8)
    axes.set_aspect("equal")
    _speed_bar(figure, axes, points)
    axes.set_xlabel("x (m)")
    axes.set_ylabel("y (m)")
    axes.set_title(lap.metadata["track"])
    figure.tight_layout()
    return figure


def _tyres(plt, lap, _):
    figure, (top, bottom) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for corner in CORNERS:
        code = CORNER_CODES[corner]
        top.plot(lap["s_m"], lap[f"fz_{code}_n"], lw=0.8, label=code)
        bottom.plot(lap["s_m"], lap[f"camber_{code}_deg"], lw=0.8, label=code)
    top.set_ylabel("vertical load (N)")
    bottom.set_ylabel("camber (deg, + top out)")
    bottom.set_xlabel("distance (m)")
    top.legend(loc="upper right", ncol=4)
    figure.tight_layout()
    return figure


def _speed_bar(figure, axes, points) -> None:
    """A speed colour bar beside ``axes``, as tall as the axes (an equal-aspect axes is
    shorter than its figure, and a plain colour bar takes the figure's height)."""
    from mpl_toolkits.axes_grid1 import make_axes_locatable  # lazy: matplotlib

    bar = make_axes_locatable(axes).append_axes("right", size="4%", pad=0.12)
    figure.colorbar(points, cax=bar, label="speed (km/h)")


def _safe(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in name).strip("_") or "lap"
