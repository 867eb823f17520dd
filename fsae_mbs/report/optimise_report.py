"""The plots and the HTML page of an optimisation study (``DIR/optimise.html``).

Spearman matrix of the objectives, the surrogates' cross-validated errors against the
sample size, predicted against actual values, a scatter matrix of the sampled cases,
the Pareto plots (surrogate cloud, its Pareto set and the confirmed designs) and
parallel coordinates of the Pareto designs. Reads what
:mod:`fsae_mbs.studies.optimise` wrote into ``DIR/optimise/``.
"""

from __future__ import annotations

import html
import itertools
from pathlib import Path

import numpy as np

from fsae_mbs.figures import pyplot, save
from fsae_mbs.report.study_report import _STYLE, _html_table, _image
from fsae_mbs.studies.optimise import OPTIMISE_DIR, load_outcome
from fsae_mbs.studies.store import StudyReader
from fsae_mbs.studies.surrogates import LABELS

COLOURS = {"mlp": "tab:blue", "rbf": "tab:orange", "quadratic": "tab:green"}


def spearman_plot(outcome, path: Path) -> Path:
    """Heat map of the Spearman rank correlations between the objectives."""
    matrix = np.array(outcome.spearman)
    names = outcome.objectives
    plt = pyplot()
    size = 1.2 * len(names) + 2.5
    figure, axis = plt.subplots(figsize=(size + 1.0, size))
    image = axis.imshow(matrix, vmin=-1, vmax=1, cmap="coolwarm")
    axis.set_xticks(range(len(names)), names, rotation=30, ha="right")
    axis.set_yticks(range(len(names)), names)
    for (i, j), value in np.ndenumerate(matrix):
        axis.text(j, i, f"{value:+.2f}", ha="center", va="center", fontsize=9)
    figure.colorbar(image, label="Spearman rank correlation")
    axis.set_title("Objectives: rank correlation (dropped above the limit)")
    figure.tight_layout()
    return save(figure, path)


def _panels(plt, count: int, width: float, height: float, columns: int = 3):
    """A figure of ``count`` panels, at most ``columns`` a row; the axes in reading order
    (the unused ones of the last row hidden)."""
    columns = min(count, columns)
    rows = -(-count // columns)
    figure, axes = plt.subplots(rows, columns, figsize=(width * columns, height * rows),
                                squeeze=False)  # fmt: skip
    axes = list(axes.ravel())
    for axis in axes[count:]:
        axis.set_visible(False)
    return figure, axes[:count]


def error_curve_plot(outcome, path: Path) -> Path:
    """Normalised error standard deviation against the number of cases, per objective."""
    plt = pyplot()
    kept = outcome.kept
    figure, axes = _panels(plt, len(kept), 4.4, 3.8)
    for axis, name in zip(axes, kept, strict=False):
        for kind in dict.fromkeys(e["surrogate"] for e in outcome.error_curve):
            rows = [
                e for e in outcome.error_curve if e["surrogate"] == kind and e["objective"] == name
            ]
            axis.plot(
                [e["cases"] for e in rows],
                [e["normalised_std"] for e in rows],
                "-o",
                color=COLOURS.get(kind),
                label=LABELS.get(kind, kind),
            )
        axis.set_xscale("log", base=2)
        axis.set_yscale("log")
        axis.set_xlabel("cases in the sample")
        axis.set_title(name, fontsize=10)
        axis.grid(alpha=0.3, which="both")
    axes[0].set_ylabel("CV error std / value std")
    axes[0].legend(fontsize=8)
    figure.suptitle("Cross-validated surrogate error against the sample size")
    figure.tight_layout(rect=(0, 0, 1, 0.97))  # room for the suptitle
    return save(figure, path)


def prediction_plot(outcome, table, predictions, path: Path) -> Path:
    """Out-of-fold prediction against the full model, per objective and surrogate."""
    plt = pyplot()
    kept = outcome.kept
    figure, axes = _panels(plt, len(kept), 4.4, 4.2)
    rows = table.set_index("case_id").loc[predictions["case_id"]]
    for axis, name in zip(axes, kept, strict=False):
        actual = rows[name].to_numpy(float)
        sign = -1.0 if name.startswith("max:") else 1.0
        for column in [c for c in predictions if c.endswith(f":{name}")]:
            kind = column.split(":")[1]
            axis.plot(actual, sign * predictions[column], "o", ms=3, alpha=0.7,
                      color=COLOURS.get(kind), label=kind)  # fmt: skip
        low, high = actual.min(), actual.max()
        axis.plot([low, high], [low, high], "k-", lw=0.8)
        axis.set_xlabel(f"{name} (full model)")
        axis.set_ylabel("cross-validated prediction")
        axis.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    figure.suptitle("Surrogates: k-fold predictions against the full model")
    figure.tight_layout(rect=(0, 0, 1, 0.97))  # room for the suptitle
    return save(figure, path)


def scatter_matrix_plot(study, table, names, path: Path) -> Path:
    """Scatter matrix of the sampled cases' factors and kept objectives."""
    from pandas.plotting import scatter_matrix  # lazy: pandas

    plt = pyplot()
    columns = [f.name for f in study.factors] + list(names)
    count = len(columns)
    figure, axes = plt.subplots(count, count, figsize=(1.5 * count + 1, 1.5 * count + 1))
    frame = table[columns].astype(float)
    frame.columns = [c.replace("front.", "f.").replace("rear.", "r.") for c in columns]
    scatter_matrix(frame, ax=axes, s=6, alpha=0.6, diagonal="hist")
    for axis in axes.ravel():
        axis.xaxis.label.set_rotation(60)
        axis.yaxis.label.set_rotation(0)
        axis.yaxis.label.set_ha("right")
        axis.tick_params(labelsize=5)
        axis.xaxis.label.set_fontsize(7)
        axis.yaxis.label.set_fontsize(7)
    figure.suptitle("Sampled cases: factors and objectives")
    figure.subplots_adjust(left=0.12, bottom=0.12, top=0.96)
    return save(figure, path)


def pareto_plots(outcome, table, cloud, designs, confirmed, path: Path) -> Path:
    """Each pair of kept objectives: surrogate cloud, its Pareto set, the sampled cases
    and the confirmed designs (full model)."""
    plt = pyplot()
    pairs = list(itertools.combinations(outcome.kept, 2)) or [(outcome.kept[0],) * 2]
    figure, axes = _panels(plt, len(pairs), 5.2, 4.6)
    for axis, (a, b) in zip(axes, pairs, strict=False):
        axis.plot(cloud[a], cloud[b], ".", ms=1, color="0.8", label="surrogate (sample)")
        axis.plot(table[a], table[b], "o", ms=3, color="0.45", label="cases (full model)")
        axis.plot(designs[a], designs[b], ".", ms=3, color="tab:red", label="surrogate Pareto set")
        if len(confirmed):
            front = confirmed["nondominated"].astype(bool)
            axis.plot(confirmed[a], confirmed[b], "k*", ms=10, label="confirmed (full model)")
            axis.plot(confirmed[a][~front], confirmed[b][~front], "kx", ms=10,
                      label="confirmed, dominated")  # fmt: skip
        axis.set_xlabel(a)
        axis.set_ylabel(b)
        axis.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    figure.suptitle("Pareto set of the surrogates and its confirmation")
    figure.tight_layout(rect=(0, 0, 1, 0.97))  # room for the suptitle
    return save(figure, path)


def parallel_plot(study, outcome, designs, path: Path) -> Path:
    """Parallel coordinates of the Pareto designs (each axis scaled to its range),
    coloured by the first kept objective."""
    plt = pyplot()
    columns = [f.name for f in study.factors] + list(outcome.kept)
    values = designs[columns].to_numpy(float)
    low = np.array(
        [f.bounds[0] for f in study.factors] + list(values[:, len(study.factors) :].min(0))
    )
    high = np.array(
        [f.bounds[1] for f in study.factors] + list(values[:, len(study.factors) :].max(0))
    )
    scaled = (values - low) / np.where(high > low, high - low, 1.0)
    shown = np.random.default_rng(0).permutation(len(scaled))[:600]
    colour = scaled[shown, len(study.factors)]
    figure, axis = plt.subplots(figsize=(1.1 * len(columns) + 3, 4.8))
    cmap = plt.get_cmap("viridis")
    for row, c in zip(scaled[shown], colour, strict=True):
        axis.plot(range(len(columns)), row, color=cmap(c), alpha=0.35, lw=0.8)
    labels = [f"{c}\n{lo:.4g} .. {hi:.4g}" for c, lo, hi in zip(columns, low, high, strict=True)]
    axis.set_xticks(range(len(columns)), labels, rotation=35, ha="right", fontsize=7)
    axis.set_ylabel("position in range")
    axis.set_title(f"Pareto designs ({len(designs)}; colour: {outcome.kept[0]})")
    axis.grid(alpha=0.3)
    figure.tight_layout()
    return save(figure, path)


def write_optimise_report(folder) -> Path:
    """``DIR/optimise.html`` (and ``DIR/optimise/plots/``) of an optimised study folder."""
    import pandas as pd  # lazy: pandas

    folder = Path(folder)
    data = folder / OPTIMISE_DIR
    reader = StudyReader(folder)
    study, outcome = reader.study, load_outcome(folder)
    table = reader.table()
    table = table[table["feasible"].astype(bool)]
    designs = pd.read_csv(data / "pareto_designs.csv")
    cloud = pd.read_csv(data / "surrogate_cloud.csv")
    predictions = pd.read_csv(data / "cv_predictions.csv")
    confirmed = pd.DataFrame(outcome.confirmed)
    plots_dir = data / "plots"
    plots = [
        spearman_plot(outcome, plots_dir / "spearman.png"),
        error_curve_plot(outcome, plots_dir / "error_curve.png"),
        prediction_plot(outcome, table, predictions, plots_dir / "cv_predictions.png"),
        pareto_plots(outcome, table, cloud, designs, confirmed, plots_dir / "pareto.png"),
        parallel_plot(study, outcome, designs, plots_dir / "parallel_coordinates.png"),
        scatter_matrix_plot(study, table, outcome.kept, plots_dir / "scatter_matrix.png"),
    ]
    names = outcome.objectives
    spearman = pd.DataFrame(outcome.spearman, columns=names).round(3)
    spearman.insert(0, "objective", names)
    share = outcome.pareto_share
    parts = [
        f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(study.name)}"
        f" optimisation</title><style>{_STYLE}</style></head><body>",
        f"<h1>Set-up optimisation: {html.escape(study.name)}</h1>",
        "<table class='summary'>",
        f"<tr><td>Analysis</td><td>{html.escape(study.analysis.label)}</td></tr>",
        f"<tr><td>Sample</td><td>{outcome.cases} feasible cases ({study.design.kind}), "
        f"{outcome.seconds_per_case:.2f} s per case</td></tr>",
        f"<tr><td>Objectives kept</td><td>{html.escape(', '.join(outcome.kept))}</td></tr>",
        "<tr><td>Dropped</td><td>"
        + html.escape("; ".join(f"{k} ({v})" for k, v in outcome.dropped.items()) or "none")
        + "</td></tr>",
        "<tr><td>Surrogate used</td><td>"
        + html.escape(", ".join(f"{k}: {v}" for k, v in outcome.chosen.items()))
        + "</td></tr>",
        f"<tr><td>Pareto set</td><td>{outcome.pareto_size} of {outcome.pareto_samples} "
        f"surrogate evaluations ({outcome.evaluation_s:.2f} s evaluation, "
        f"{outcome.filter_s:.2f} s non-dominated filter)</td></tr>",
        f"<tr><td>Pareto classification (CV)</td><td>{share['true_front_found']:.0%} of the "
        f"{share['true_front_size']} non-dominated sampled cases found; "
        f"{share['classified_correctly']:.0%} of all cases classified correctly</td></tr>",
        f"<tr><td>Confirmed</td><td>{len(confirmed)} designs on the full model, "
        f"{outcome.confirmed_nondominated} non-dominated among them</td></tr></table>",
        "<h2>Spearman rank correlation of the objectives</h2>",
        _html_table(spearman),
        "<h2>Cross-validated approximation errors (whole sample)</h2>",
        _html_table(pd.DataFrame(outcome.cv_errors)),
    ]
    if len(confirmed):
        parts += ["<h2>Confirmed designs (full model)</h2>", _html_table(confirmed)]
    parts += ["<h2>Plots</h2>", *(_image(p) for p in plots)]
    parts += [
        "<h2>Error against the sample size</h2>",
        _html_table(pd.DataFrame(outcome.error_curve)),
    ]
    parts.append("</body></html>")
    path = folder / "optimise.html"
    path.write_text("\n".join(parts))
    return path
