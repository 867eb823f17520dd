"""The plots and the HTML summary of a set-up study.

Main effects (each objective against each factor), an interaction heat map of the first
two factors, the Pareto front of the first two objectives, and one self-contained HTML
page (plots embedded) beside the store. Only feasible cases enter the plots' means (all
completed cases when none is feasible, and the plot says so); the main-effect plots mark
the infeasible cases.
"""

from __future__ import annotations

import base64
import html
import math
from pathlib import Path

import numpy as np

from fsae_mbs.figures import pyplot, save
from fsae_mbs.report.labels import objective_label, quantity_label
from fsae_mbs.studies.answers import best_cases, write_best_setups
from fsae_mbs.studies.pareto import pareto_mask
from fsae_mbs.studies.store import StudyReader, case_columns
from fsae_mbs.studies.study_file import Study

#: Above this many distinct values a factor is binned for means and heat maps.
MAX_LEVELS = 12
BINS = 5


def _completed(table):
    """The cases that ran to an end (passed or failed; not the errors)."""
    return table[table["status"] != "error"]


def _effect_rows(study: Study, table, factor):
    """Completed rows that show ``factor``'s effect (one-at-a-time: the others at base)."""
    rows = _completed(table)
    if study.design.kind == "one_at_a_time":
        for other in study.factors:
            if other.name != factor.name:
                rows = rows[rows[other.name] == study.base_value(other)]
    return rows


def _levels(values) -> tuple[np.ndarray, np.ndarray]:
    """Group keys of ``values``: the values themselves, or bin centres when many."""
    values = np.asarray(values)
    unique = np.unique(values)
    if values.dtype.kind not in "fi" or unique.size <= MAX_LEVELS:
        return values, unique
    edges = np.linspace(values.min(), values.max(), BINS + 1)
    centres = 0.5 * (edges[:-1] + edges[1:])
    index = np.clip(np.digitize(values, edges[1:-1]), 0, BINS - 1)
    return centres[index], centres


def main_effects_plot(study: Study, table, objective, path: Path) -> Path:
    """One panel per factor: every completed case (the infeasible ones marked) and the
    mean per level of ``objective`` over the feasible cases, or over all completed ones
    when none is feasible (the plot says so)."""
    plt = pyplot()
    count = len(study.factors)
    figure, axes = plt.subplots(
        1, count, figsize=(3.6 * count + 0.6, 3.4), squeeze=False, sharey=True
    )
    any_feasible = table["feasible"].astype(bool).any()
    for axis, factor in zip(axes[0], study.factors, strict=True):
        rows = _effect_rows(study, table, factor)
        x = rows[factor.name].to_numpy()
        y = rows[objective.name].to_numpy(dtype=float)
        feasible = rows["feasible"].to_numpy(dtype=bool)
        groups, levels = _levels(x)
        counted = feasible if any_feasible else np.ones_like(feasible)
        means = [_finite_mean(y[counted & (groups == level)]) for level in levels]
        positions = levels if levels.dtype.kind in "fi" else np.arange(levels.size)
        scatter_x = x if levels.dtype.kind in "fi" else np.searchsorted(levels, x)
        if feasible.any():
            axis.plot(scatter_x[feasible], y[feasible], "o", color="0.6", markersize=4,
                      label="feasible cases")  # fmt: skip
        if not feasible.all():
            axis.plot(scatter_x[~feasible], y[~feasible], "x", color="tab:red", markersize=5,
                      label="infeasible (constraints)")  # fmt: skip
        axis.plot(positions, means, "-o", color="tab:blue",
                  label="mean" if any_feasible else "mean of all (none feasible)")  # fmt: skip
        if levels.dtype.kind not in "fi":
            axis.set_xticks(positions, levels)
        axis.set_xlabel(quantity_label(factor.name))
        axis.grid(alpha=0.3)
    axes[0][0].set_ylabel(objective_label(objective))
    axes[0][0].legend(fontsize=8)
    figure.suptitle(f"{study.name}: main effects on {objective_label(objective)}")
    figure.tight_layout()
    return save(figure, path)


def interaction_plot(study: Study, table, objective, path: Path) -> Path | None:
    """Heat map of the mean ``objective`` over the first two factors (None with fewer)."""
    if len(study.factors) < 2:
        return None
    first, second = study.factors[:2]
    rows = table[table["feasible"].astype(bool)]
    if rows.empty:
        return None
    x_groups, x_levels = _levels(rows[first.name].to_numpy())
    y_groups, y_levels = _levels(rows[second.name].to_numpy())
    values = rows[objective.name].to_numpy(dtype=float)
    grid = np.full((y_levels.size, x_levels.size), np.nan)
    for j, y_level in enumerate(y_levels):
        for i, x_level in enumerate(x_levels):
            inside = (x_groups == x_level) & (y_groups == y_level)
            if inside.any():
                grid[j, i] = np.nanmean(values[inside])
    plt = pyplot()
    figure, axis = plt.subplots(figsize=(6.0, 4.6))
    image = axis.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
    axis.set_xticks(range(x_levels.size), [_label(v) for v in x_levels])
    axis.set_yticks(range(y_levels.size), [_label(v) for v in y_levels])
    middle = np.nanmean([np.nanmin(grid), np.nanmax(grid)])
    for (j, i), value in np.ndenumerate(grid):
        if math.isfinite(value):
            colour = "k" if value > middle else "w"  # dark text on the bright (high) cells
            axis.text(i, j, f"{value:.4g}", ha="center", va="center", color=colour, fontsize=8)
    axis.set_xlabel(quantity_label(first.name))
    axis.set_ylabel(quantity_label(second.name))
    figure.colorbar(image, label=objective_label(objective))
    axis.set_title(f"mean {objective_label(objective)}")
    figure.tight_layout()
    return save(figure, path)


def pareto_plot(study: Study, table, path: Path) -> Path | None:
    """The first two objectives of every completed case (the infeasible ones marked), the
    feasible cases' Pareto front joined."""
    if len(study.objectives) < 2:
        return None
    first, second = study.objectives[:2]
    completed = _completed(table)
    rows = completed[completed["feasible"].astype(bool)]
    if rows.empty:
        return None
    x = rows[first.name].to_numpy(dtype=float)
    y = rows[second.name].to_numpy(dtype=float)
    front = pareto_mask(
        np.column_stack([[first.score(v) for v in x], [second.score(v) for v in y]])
    )
    order = np.argsort(x[front])
    plt = pyplot()
    figure, axis = plt.subplots(figsize=(6.0, 4.6))
    others = completed[~completed["feasible"].astype(bool)]
    if len(others):
        axis.plot(others[first.name].to_numpy(dtype=float),
                  others[second.name].to_numpy(dtype=float), "x", color="tab:red",
                  label="infeasible (constraints)")  # fmt: skip
    axis.plot(x, y, "o", color="0.6", label="feasible cases")
    axis.plot(x[front][order], y[front][order], "-o", color="tab:blue", label="Pareto front")
    axis.set_xlabel(objective_label(first))
    axis.set_ylabel(objective_label(second))
    axis.grid(alpha=0.3)
    axis.legend()
    axis.set_title(f"{study.name}: Pareto front")
    figure.tight_layout()
    return save(figure, path)


def _finite_mean(values) -> float:
    """Mean of the finite values (NaN when there are none: a metric a case lacks)."""
    values = values[np.isfinite(values)]
    return float(values.mean()) if values.size else math.nan


def _label(value) -> str:
    """A level as a tick label: up to six significant figures, never in e-notation."""
    if isinstance(value, float | np.floating):
        return np.format_float_positional(value, precision=6, fractional=False, trim="-")
    return str(value)


def write_plots(study: Study, table, folder) -> list[Path]:
    """Every plot of the study into ``folder``; returns the files."""
    folder = Path(folder)
    files = []
    if _completed(table).empty:
        return files
    for objective in study.objectives:
        stem = objective.name.replace(":", "_")
        files.append(main_effects_plot(study, table, objective, folder / f"effects_{stem}.png"))
        heat = interaction_plot(study, table, objective, folder / f"interaction_{stem}.png")
        files += [heat] if heat else []
    pareto = pareto_plot(study, table, folder / "pareto.png")
    return files + ([pareto] if pareto else [])


# -- HTML ----------------------------------------------------------------------------------


def _html_table(frame, limit: int | None = None) -> str:
    shown = frame if limit is None else frame.head(limit)
    return shown.to_html(
        index=False,
        border=0,
        classes="cases",
        na_rep="",
        float_format=lambda v: f"{v:.5g}",
        escape=True,
    )


def _image(path: Path) -> str:
    data = base64.b64encode(Path(path).read_bytes()).decode()
    return (
        f'<figure><img src="data:image/png;base64,{data}" alt="{html.escape(path.stem)}">'
        f"<figcaption>{html.escape(path.name)}</figcaption></figure>"
    )


_STYLE = """
body { font-family: sans-serif; margin: 2em; color: #222; max-width: 1200px; }
table.cases { border-collapse: collapse; font-size: 0.85em; }
table.cases td, table.cases th { padding: 0.2em 0.6em; border-bottom: 1px solid #ddd; }
table.cases th { background: #f0f0f0; text-align: left; }
figure { margin: 1em 0; } img { max-width: 100%; }
.summary td { padding: 0.1em 1em 0.1em 0; }
"""


def write_html(study: Study, table, folder, plots: list[Path], setups: list[Path]) -> Path:
    """``summary.html`` in ``folder``: counts, best cases, plots (embedded), failures, cases."""
    folder = Path(folder)
    columns = case_columns(study)
    counts = table["status"].value_counts().to_dict() if len(table) else {}
    parts = [
        f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(study.name)}"
        f"</title><style>{_STYLE}</style></head><body>",
        f"<h1>Set-up study: {html.escape(study.name)}</h1>",
        f"<p>{html.escape(study.description)}</p>" if study.description else "",
        "<table class='summary'>",
        f"<tr><td>Analysis</td><td>{html.escape(study.analysis.label)}</td></tr>",
        f"<tr><td>Vehicle</td><td>{html.escape(str(study.vehicle_dir))}</td></tr>",
        f"<tr><td>Design</td><td>{html.escape(study.design.kind)}</td></tr>",
        f"<tr><td>Cases</td><td>{len(table)} stored: "
        + ", ".join(f"{n} {html.escape(str(s))}" for s, n in sorted(counts.items()))
        + f"; {int(table['feasible'].astype(bool).sum()) if len(table) else 0} feasible</td></tr>",
        f"<tr><td>Wall time</td><td>{table['wall_time_s'].sum() if len(table) else 0:.1f} s "
        "of case time</td></tr></table>",
    ]
    best = best_cases(study, table)
    if best:
        import pandas as pd  # lazy: pandas

        frame = pd.DataFrame(
            [{"objective": name, **row[columns].to_dict()} for name, row in best.items()]
        )
        parts += ["<h2>Best cases</h2>", _html_table(frame)]
        if setups:
            names = ", ".join(html.escape(p.name) for p in setups)
            parts.append(f"<p>Best set-ups written as {names} (use with <code>--setup</code>).</p>")
    parts += ["<h2>Plots</h2>", *(_image(p) for p in plots)] if plots else []
    failures = table[~table["status"].isin(["passed", "failed"])] if len(table) else table
    if len(failures):
        frame = failures[["case_id", *[f.name for f in study.factors], "status", "reason"]]
        parts += [f"<h2>Errors ({len(failures)})</h2>", _html_table(frame)]
    if len(table):
        parts += ["<h2>All cases</h2>", _html_table(table[columns])]
    parts.append("</body></html>")
    path = folder / "summary.html"
    path.write_text("\n".join(parts))
    return path


def write_report(folder) -> list[Path]:
    """Best set-up files, plots (``plots/``) and ``summary.html`` of a study folder."""
    folder = Path(folder)
    reader = StudyReader(folder)
    table = reader.table()
    setups = write_best_setups(reader.study, table, folder) if len(table) else []
    plots = write_plots(reader.study, table, folder / "plots")
    return [*setups, *plots, write_html(reader.study, table, folder, plots, setups)]
