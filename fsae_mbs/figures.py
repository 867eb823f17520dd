"""Figures written to files: the one place that chooses matplotlib's backend."""

from __future__ import annotations

from pathlib import Path


def pyplot():
    """``matplotlib.pyplot`` on the file-writing Agg backend, loaded on first use.

    Every plotting module asks here, so that no command needs a display and importing
    the package never pays for matplotlib.
    """
    import matplotlib  # lazy: matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # lazy: matplotlib

    return plt


def save(figure, path) -> Path:
    """Write ``figure`` to ``path`` (PNG, 110 dpi; folders created) and free it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=110)
    pyplot().close(figure)
    return path
