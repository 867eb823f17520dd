"""What the events' plots share (PNG files, matplotlib's Agg backend): a figure of stacked
panels, its saving, the corner styles and a panel-per-channel time plot. Each event draws
its own figure in its module.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from fsae_mbs.figures import pyplot, save

CORNER_STYLE = {"fl": "C0-", "fr": "C1-", "rl": "C2--", "rr": "C3--"}
#: Figure width and the margins around and between the panels, inches: fixed, so that
#: saving draws once (a tight layout measured every label first: 40 % of the time).
WIDTH_IN = 7.0
MARGINS_IN = {"left": 0.85, "right": 0.2, "top": 0.4, "bottom": 0.55, "between": 0.55}


#: Height of one more line of the top panel's title, inches.
TITLE_LINE_IN = 0.22


def new_figure(rows: int = 1, height: float = 3.2, title_lines: int = 1):
    """A figure of ``rows`` panels stacked, ``height`` inches each, with room above for a
    title of ``title_lines`` lines: (figure, axes)."""
    plt = pyplot()
    m = {**MARGINS_IN, "top": MARGINS_IN["top"] + (title_lines - 1) * TITLE_LINE_IN}
    total = height * rows + m["top"] - MARGINS_IN["top"]
    figure, axes = plt.subplots(rows, 1, figsize=(WIDTH_IN, total), squeeze=False)
    bottom, top = m["bottom"] / total, 1.0 - m["top"] / total
    panel = (total - m["top"] - m["bottom"] - (rows - 1) * m["between"]) / rows
    figure.subplots_adjust(
        left=m["left"] / WIDTH_IN, right=1.0 - m["right"] / WIDTH_IN, bottom=bottom, top=top,
        hspace=m["between"] / panel,
    )  # fmt: skip
    return figure, axes[:, 0]


def save_figure(figure, file: Path) -> Path:
    """Write ``figure`` to ``file``; returns the path."""
    return save(figure, file)


def time_plot(time_s, series: Mapping[str, np.ndarray], file: Path, title: str) -> Path:
    """Several channels against time, one panel each."""
    figure, axes = new_figure(len(series), height=2.2)
    for axis, (label, values) in zip(axes, series.items(), strict=True):
        axis.plot(time_s, values, "C0-")
        axis.set(ylabel=label)
        axis.grid(True, alpha=0.3)
    axes[0].set_title(title)
    axes[-1].set_xlabel("time [s]")
    return save_figure(figure, file)
