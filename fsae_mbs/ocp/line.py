"""The optimal racing line as a track file, for the quasi-static lap to drive.

The line of an :class:`~fsae_mbs.ocp.result.OcpResult` (ground frame of the track, m)
becomes a centreline CSV (``x_m,y_m,w_tr_right_m,w_tr_left_m``, the layout of
:mod:`fsae_mbs.io.track_csv`): each point of the line with the distances to the track's
right and left edges from there (``w_right + n``, ``w_left - n``; ``n`` the line's offset,
positive left). A closed lap stays closed (its last point is not repeated).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np


def racing_line_table(result, track) -> np.ndarray:
    """``(x_m, y_m, w_tr_right_m, w_tr_left_m)`` rows of the line, m."""
    offset = np.asarray(result.states["n"], dtype=float)
    right = track.interpolate(result.s_m, track.width_right_m) + offset
    left = track.interpolate(result.s_m, track.width_left_m) - offset
    return np.column_stack([result.x_m, result.y_m, right, left])


def write_racing_line(result, track, path: str | Path) -> Path:
    """Write the racing line of ``result`` on ``track`` as a track CSV; returns the path."""
    path = Path(path)
    rows = racing_line_table(result, track)
    closed = "true" if track.closed else "false"
    header = (
        f"# name = {track.name} optimal racing line\n# closed = {closed}\n"
        "# x_m,y_m,w_tr_right_m,w_tr_left_m\n"
    )
    body = "\n".join(",".join(f"{v:.6f}" for v in row) for row in rows)
    path.write_text(header + body + "\n")
    return path
