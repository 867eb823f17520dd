"""Set-up optimisation with a global approximation: sample, fit, search, confirm.

1. The study's cases (its design: a Sobol sequence) run on the full model into the store.
2. Objectives whose Spearman rank correlation with an earlier one exceeds the study's
   ``spearman_limit`` are dropped as redundant.
3. Each surrogate of :mod:`~fsae_mbs.studies.surrogates` is cross-validated on every kept
   objective, on the whole sample and on its leading 16, 32, ... cases (the error against
   the sample size); per objective the one of least normalised error standard deviation
   is kept.
4. The kept surrogates are evaluated on ``pareto_samples`` Sobol points and the
   non-dominated set is filtered (:func:`~fsae_mbs.studies.pareto.pareto_mask`).
5. ``confirm`` designs spread over that set run on the full model (``DIR/confirm``).

Everything lands in ``DIR/optimise/`` (CSV tables, ``optimise.json``) for the report.
All objectives are handled as scores, smaller better (maximised ones negated).
"""

from __future__ import annotations

import dataclasses
import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fsae_mbs.result import json_text
from fsae_mbs.studies.pareto import pareto_mask
from fsae_mbs.studies.runner import run_study, study_tasks
from fsae_mbs.studies.store import StudyReader
from fsae_mbs.studies.study_file import Design, Study
from fsae_mbs.studies.surrogates import (
    approximation_errors,
    cross_validated,
    make_surrogate,
    predict,
)

OPTIMISE_DIR = "optimise"
#: The smallest sample of the error-against-size curve.
FIRST_SIZE = 16


@dataclass
class OptimiseOutcome:
    """What the surrogate stage found (also written to ``optimise/optimise.json``)."""

    cases: int
    objectives: list[str]
    kept: list[str]
    dropped: dict[str, str]
    spearman: list[list[float]]
    cv_errors: list[dict]
    error_curve: list[dict]
    chosen: dict[str, str]
    pareto_share: dict[str, float]
    pareto_samples: int
    pareto_size: int
    evaluation_s: float
    filter_s: float
    confirmed: list[dict] = field(default_factory=list)
    confirmed_nondominated: int = 0
    seconds_per_case: float = 0.0


def unit_points(study: Study, table) -> np.ndarray:
    """The cases' factor values as points of the unit cube (cases x factors)."""
    return np.column_stack([f.to_unit(table[f.name].to_numpy(float)) for f in study.factors])


def scores(study: Study, table, names) -> np.ndarray:
    """The named objectives of the cases as scores (smaller better), cases x objectives."""
    objectives = {o.name: o for o in study.objectives}
    return np.column_stack(
        [[objectives[n].score(v) for v in table[n].to_numpy(float)] for n in names]
    )


def redundant(study: Study, table, limit: float) -> tuple[np.ndarray, list[str], dict]:
    """Spearman matrix of the objectives, the kept ones and ``{dropped: reason}``."""
    from scipy.stats import spearmanr  # lazy: scipy

    names = [o.name for o in study.objectives]
    values = table[names].to_numpy(float)
    if len(names) == 1:
        return np.ones((1, 1)), names, {}
    matrix = np.atleast_2d(spearmanr(values).statistic)
    kept, dropped = [], {}
    for i, name in enumerate(names):
        twin = next((k for k in kept if abs(matrix[i, names.index(k)]) > limit), None)
        if twin is None:
            kept.append(name)
        else:
            rho = matrix[i, names.index(twin)]
            dropped[name] = f"Spearman {rho:+.3f} with {twin}"
    return matrix, kept, dropped


def sample_sizes(cases: int, folds: int) -> list[int]:
    """16, 32, ... below ``cases``, then ``cases`` (each at least 2 x ``folds``)."""
    sizes, size = [], FIRST_SIZE
    while size < cases:
        if size >= 2 * folds:
            sizes.append(size)
        size *= 2
    return [*sizes, cases]


def large_sample(study: Study, samples: int, seed: int) -> np.ndarray:
    """``samples`` Sobol points, snapped to the factors' values (whole clicks)."""
    from scipy.stats import qmc  # lazy: scipy

    unit = qmc.Sobol(d=len(study.factors), scramble=True, seed=seed + 1).random(samples)
    for i, factor in enumerate(study.factors):
        unit[:, i] = factor.to_unit(factor.from_unit(unit[:, i]))
    return unit


def spread_picks(points: np.ndarray, count: int) -> np.ndarray:
    """Indices of ``count`` rows of ``points`` spread over them: the best of each
    column first, then each time the row farthest (normalised) from those picked."""
    if len(points) <= count:
        return np.arange(len(points))
    low, span = points.min(axis=0), np.ptp(points, axis=0)
    scaled = (points - low) / np.where(span > 0, span, 1.0)
    picks = list(dict.fromkeys(int(np.argmin(scaled[:, j])) for j in range(scaled.shape[1])))
    picks = picks[:count]
    distance = np.min(np.linalg.norm(scaled[:, None, :] - scaled[picks][None], axis=2), axis=1)
    while len(picks) < count:
        picks.append(int(np.argmax(distance)))
        distance = np.minimum(distance, np.linalg.norm(scaled - scaled[picks[-1]], axis=1))
    return np.array(picks)


def fit_and_search(study: Study, table, out: Path) -> tuple[OptimiseOutcome, object]:
    """Steps 2-4 on the stored ``table`` (feasible cases); returns the outcome and the
    surrogate's Pareto designs (a DataFrame of factors and predicted objectives)."""
    import pandas as pd  # lazy: pandas

    spec = study.optimise
    rows = table[table["feasible"].astype(bool)].sort_values("case_index")
    x = unit_points(study, rows)
    matrix, kept, dropped = redundant(study, rows, spec.spearman_limit)
    y = scores(study, rows, kept)
    cv_errors, curve, oof = [], [], {}
    for kind in spec.surrogates:
        for size in sample_sizes(len(rows), spec.folds):
            for j, name in enumerate(kept):
                predicted = cross_validated(kind, x[:size], y[:size, j], spec.folds, spec.seed)
                errors = approximation_errors(y[:size, j], predicted)
                curve.append({"surrogate": kind, "objective": name, "cases": size, **errors})
                if size == len(rows):
                    cv_errors.append({"surrogate": kind, "objective": name, **errors})
                    oof[kind, name] = predicted
    chosen = {
        name: min(
            spec.surrogates,
            key=lambda k: _finite_or_inf(
                next(e for e in cv_errors if e["surrogate"] == k and e["objective"] == name)[
                    "normalised_std"
                ]
            ),
        )
        for name in kept
    }
    true_front = pareto_mask(y)
    predicted_front = pareto_mask(np.column_stack([oof[chosen[n], n] for n in kept]))
    share = {
        "true_front_found": float(np.mean(predicted_front[true_front])),
        "classified_correctly": float(np.mean(predicted_front == true_front)),
        "true_front_size": int(true_front.sum()),
    }
    points = large_sample(study, spec.pareto_samples, spec.seed)
    started = time.perf_counter()
    predicted = _predict_chosen(chosen, kept, x, y, points, spec.seed)
    evaluated = time.perf_counter()
    front = pareto_mask(predicted)
    filtered = time.perf_counter()
    designs = pd.DataFrame(
        {f.name: f.from_unit(points[front, i]) for i, f in enumerate(study.factors)}
    )
    objectives = {o.name: o for o in study.objectives}
    for j, name in enumerate(kept):
        designs[name] = [objectives[name].score(v) for v in predicted[front, j]]  # back to values
    outcome = OptimiseOutcome(
        cases=len(rows),
        objectives=[o.name for o in study.objectives],
        kept=kept,
        dropped=dropped,
        spearman=matrix.tolist(),
        cv_errors=cv_errors,
        error_curve=curve,
        chosen=chosen,
        pareto_share=share,
        pareto_samples=spec.pareto_samples,
        pareto_size=int(front.sum()),
        evaluation_s=evaluated - started,
        filter_s=filtered - evaluated,
        seconds_per_case=float(rows["wall_time_s"].mean()),
    )
    folder = out / OPTIMISE_DIR
    folder.mkdir(parents=True, exist_ok=True)
    designs.to_csv(folder / "pareto_designs.csv", index=False)
    pd.DataFrame({f"oof:{k}:{n}": v for (k, n), v in oof.items()}).assign(
        case_id=rows["case_id"].to_numpy()
    ).to_csv(folder / "cv_predictions.csv", index=False)
    sample = np.random.default_rng(spec.seed).choice(
        len(points), min(20000, len(points)), replace=False
    )
    cloud = pd.DataFrame(predicted[sample], columns=kept)
    for name in kept:
        cloud[name] = cloud[name].map(objectives[name].score)
    cloud.to_csv(folder / "surrogate_cloud.csv", index=False)
    return outcome, designs


def _predict_chosen(chosen: dict, kept: list, x, y, points, seed: int) -> np.ndarray:
    """Each kept objective predicted at ``points`` by its chosen surrogate, fitted on all
    cases; the objectives sharing a kind share one model (one kernel matrix)."""
    predicted = np.empty((len(points), len(kept)))
    for kind in dict.fromkeys(chosen[n] for n in kept):
        columns = [j for j, n in enumerate(kept) if chosen[n] == kind]
        model = make_surrogate(kind, seed).fit(x, y[:, columns])
        predicted[:, columns] = predict(model, points)
    return predicted


def _finite_or_inf(value: float) -> float:
    return value if np.isfinite(value) else np.inf


def confirm(study: Study, outcome: OptimiseOutcome, designs, out: Path, executor, progress):
    """Step 5: run ``confirm`` designs spread over the surrogate's Pareto set on the full
    model; fills ``outcome.confirmed`` and the count of non-dominated confirmed designs."""
    count = study.optimise.confirm
    if count == 0 or designs.empty:
        return
    picks = designs.iloc[spread_picks(scores(study, designs, outcome.kept), count)]
    folder = out / OPTIMISE_DIR
    csv = folder / "confirm_cases.csv"
    picks[[f.name for f in study.factors]].to_csv(csv, index=False)
    confirm_study = dataclasses.replace(
        study, name=f"{study.name}_confirm", design=Design("csv", file=csv)
    )
    run_study(confirm_study, out / "confirm", executor, resume=True, progress=progress)
    # this run's picks only: the store keeps the confirmations of earlier surrogate runs
    pick_of = {task.case_id: task.index for task in study_tasks(confirm_study)}
    table = StudyReader(out / "confirm").table()
    table = table[table["case_id"].isin(pick_of) & table["feasible"].astype(bool)]
    table = table.assign(pick=table["case_id"].map(pick_of)).sort_values("pick")
    actual = scores(study, table, outcome.kept)
    front = pareto_mask(actual)
    predicted = picks.iloc[table["pick"].to_numpy()]
    outcome.confirmed = [
        {
            "case_id": row.case_id,
            **{f.name: float(table.iloc[i][f.name]) for f in study.factors},
            **{f"predicted {n}": float(predicted.iloc[i][n]) for n in outcome.kept},
            **{n: float(table.iloc[i][n]) for n in outcome.kept},
            "nondominated": bool(front[i]),
        }
        for i, row in enumerate(table.itertuples())
    ]
    outcome.confirmed_nondominated = int(front.sum())


def run_optimisation(
    study: Study, out, executor, progress: bool = True, confirm_designs: bool = True
) -> OptimiseOutcome:
    """The whole pipeline (module docstring) on ``executor``; resumes a stored sample."""
    import pandas as pd  # lazy: pandas

    out = Path(out)
    run_study(study, out, executor, resume=True, progress=progress)
    outcome, designs = fit_and_search(study, StudyReader(out).table(), out)
    if confirm_designs:
        confirm(study, outcome, designs, out, executor, progress)
    folder = out / OPTIMISE_DIR
    pd.DataFrame(outcome.cv_errors).to_csv(folder / "cv_errors.csv", index=False)
    pd.DataFrame(outcome.error_curve).to_csv(folder / "error_curve.csv", index=False)
    names = outcome.objectives
    pd.DataFrame(outcome.spearman, index=names, columns=names).to_csv(folder / "spearman.csv")
    pd.DataFrame(outcome.confirmed).to_csv(folder / "confirmed.csv", index=False)
    (folder / "optimise.json").write_text(json_text(dataclasses.asdict(outcome)))
    return outcome


def load_outcome(out) -> OptimiseOutcome:
    """The :class:`OptimiseOutcome` stored in ``DIR/optimise/optimise.json``."""
    data = json.loads((Path(out) / OPTIMISE_DIR / "optimise.json").read_text())
    return OptimiseOutcome(**data)
