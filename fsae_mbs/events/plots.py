"""What the events' plots share (PNG files, matplotlib's Agg backend): a figure of stacked
panels, its saving, the corner styles and a panel-per-channel time plot. Each event draws
its own figure in its module.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

CORNER_STYLE = {"fl": "C0-", "fr": "C1-", "rl": "C2--", "rr": "C3--"}


def new_figure(rows: int = 1, height: float = 3.2):
    """A figure of ``rows`` panels stacked, ``height`` inches each: (figure, axes)."""
    from fsae_mbs.report.figures import pyplot

    plt = pyplot()
    figure, axes = plt.subplots(rows, 1, figsize=(7.0, height * rows), squeeze=False)
    return figure, axes[:, 0]


def save_figure(figure, file: Path) -> Path:
    """Lay out and write ``figure`` to ``file``; returns the path."""
    from fsae_mbs.report.figures import save

    figure.tight_layout()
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
