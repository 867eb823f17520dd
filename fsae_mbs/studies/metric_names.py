"""The metrics each analysis gives, so that a study file's objectives and constraints are
checked when the file is read (``fsae-mbs study check``; ``study run`` before it writes
anything), not when the first case has run.

A study metric is a key of the analysis's :attr:`~fsae_mbs.result.Outcome.metrics`: a
number or boolean of its summary (``circle_time_s``, ``passed``), or ``TABLE.ITEM`` of a
per-item table (``lock_delay_s.rl``, ``sector_time_s.2``); a constraint may also name a
whole table (``min_fz_n >= 30``: every item). An ``events`` analysis names them
``EVENT.METRIC``.

The names are those of real outcomes, recorded in ``metric_names.json`` by
``python -m fsae_mbs.studies.metric_names`` (the quick variant of every registered event
and the quasi-static lap on the full model; the optimal control's from
:data:`fsae_mbs.ocp.run.SOLVE_KEYS` and :func:`fsae_mbs.ocp.run.run_ocp`'s summary).
Re-record it when an analysis's summary changes; a test compares it with fresh outcomes.
A ``function`` analysis's metrics are not known before it runs: the first passed case
checks them (:mod:`fsae_mbs.studies.runner`).
"""

from __future__ import annotations

import difflib
import json
from dataclasses import dataclass
from pathlib import Path

from fsae_mbs.errors import InputError
from fsae_mbs.events.registry import run_event
from fsae_mbs.ocp.run import SOLVE_KEYS
from fsae_mbs.studies.analyses import event_names
from fsae_mbs.vehicle.folder import load_vehicle

CATALOGUE = Path(__file__).with_name("metric_names.json")


@dataclass(frozen=True)
class MetricNames:
    """What one analysis gives.

    Attributes
    ----------
    scalars : frozenset of str
        Metrics with one value.
    tables : frozenset of str
        Per-item tables: ``TABLE.ITEM`` is a metric for any item, ``TABLE`` a constraint.
    """

    scalars: frozenset[str]
    tables: frozenset[str]

    def has_metric(self, name: str) -> bool:
        """True when ``name`` is a scalar or an item of a table (an objective's metric)."""
        return name in self.scalars or name.rpartition(".")[0] in self.tables

    def has_constraint(self, name: str) -> bool:
        """True when ``name`` is a metric or a whole table (a constraint's)."""
        return self.has_metric(name) or name in self.tables

    def listing(self) -> list[str]:
        """Every name, tables as ``TABLE.<item>``, sorted."""
        return sorted([*self.scalars, *(f"{table}.<item>" for table in self.tables)])

    def nearest(self, name: str) -> str | None:
        """The known name closest to ``name`` (a misspelling's), or None."""
        known = [*self.scalars, *self.tables]
        prefix, dot, item = name.rpartition(".")
        if dot and prefix not in self.tables:
            found = difflib.get_close_matches(prefix, list(self.tables), n=1, cutoff=0.75)
            if found:
                return f"{found[0]}.{item}"
        found = difflib.get_close_matches(name, known, n=1, cutoff=0.6)
        return found[0] if found else None


def metric_names(spec) -> MetricNames | None:
    """The metrics the analysis ``spec`` gives; None for a ``function`` (not known before
    it runs) or an event the catalogue does not hold (a plug-in's).

    Parameters
    ----------
    spec : AnalysisSpec
    """
    catalogue = _catalogue()
    if spec.kind == "event":
        return _names(catalogue["event"].get(spec.event))
    if spec.kind == "events":
        entries = [catalogue["event"].get(name) for name in spec.events]
        if any(entry is None for entry in entries):
            return None
        # each event's metrics (tables flattened item by item) as EVENT.METRIC
        scalars = {"passed"}
        tables = set()
        for name, entry in zip(spec.events, entries, strict=True):
            scalars |= {f"{name}.{key}" for key in entry["scalars"]}
            tables |= {f"{name}.{key}" for key in entry["tables"]}
        return MetricNames(frozenset(scalars), frozenset(tables))
    if spec.kind in ("lap", "ocp"):
        return _names(catalogue[spec.kind])
    return None


def check_study_metrics(spec, objectives, constraints, source: Path) -> None:
    """Refuse an objective or a constraint that names a metric ``spec`` does not give.

    Raises
    ------
    InputError
        Naming the study file, ``objectives[i].metric`` or ``constraints[i]``, the nearest
        known name and every name the analysis gives.
    """
    names = metric_names(spec)
    if names is None:
        return
    for index, objective in enumerate(objectives):
        if not names.has_metric(objective.metric):
            _fail(names, objective.metric, spec, source, f"objectives[{index}].metric")
    for index, constraint in enumerate(constraints):
        if constraint.metric != "passed" and not names.has_constraint(constraint.metric):
            _fail(names, constraint.metric, spec, source, f"constraints[{index}]")


def _fail(names: MetricNames, metric: str, spec, source: Path, key: str):
    nearest = names.nearest(metric)
    hint = f"did you mean '{nearest}'? " if nearest else ""
    raise InputError(
        f"the analysis ({spec.label}) gives no metric '{metric}': {hint}"
        f"it gives {', '.join(names.listing())}",
        file=source,
        key=key,
    )


def _names(entry: dict | None) -> MetricNames | None:
    if entry is None:
        return None
    return MetricNames(frozenset(entry["scalars"]), frozenset(entry["tables"]))


def _catalogue() -> dict:
    return json.loads(CATALOGUE.read_text())


# -- recording ----------------------------------------------------------------------------
def names_of_summary(summary: dict) -> dict[str, list[str]]:
    """The metric names of an outcome's summary: its numbers, booleans and None (a figure
    a run could not give) as scalars, its tables of such values as tables."""
    scalars, tables = [], []
    for key, value in summary.items():
        if isinstance(value, dict):
            if any(_is_figure(item) for item in value.values()):
                tables.append(key)
        elif _is_figure(value):
            scalars.append(key)
    return {"scalars": sorted(scalars), "tables": sorted(tables)}


def _is_figure(value) -> bool:
    return value is None or isinstance(value, bool | int | float)


def record(path: Path = CATALOGUE) -> dict:
    """Run every registered event (quick) and the lap on the reference car, and write the
    catalogue; the optimal control's names from its code (it needs CasADi to run)."""
    from fsae_mbs.lapsim import run_lap  # lazy: scipy
    from fsae_mbs.track import load_track  # lazy: scipy

    repo = Path(__file__).resolve().parents[2]
    car = load_vehicle(repo / "vehicles" / "fsae_reference")
    events = {name: names_of_summary(run_event(name, car, quick=True).summary)
              for name in event_names()}  # fmt: skip
    lap = run_lap(car, load_track(repo / "tracks" / "fsae_autocross.csv"))
    # run_ocp's summary: its own figures, then the solve's (with free parameters the
    # set-up's own solve as the table "baseline" and the gain against it)
    ocp_scalars = [*OCP_OWN_FIGURES, *SOLVE_KEYS]
    ocp = {"scalars": sorted(set(ocp_scalars)), "tables": sorted(OCP_TABLES)}
    catalogue = {"event": events, "lap": names_of_summary(lap.summary), "ocp": ocp}
    path.write_text(json.dumps(catalogue, indent=1, sort_keys=True) + "\n")
    return catalogue


#: The figures :func:`fsae_mbs.ocp.run.run_ocp` adds to the solve's (:data:`SOLVE_KEYS`).
OCP_OWN_FIGURES = (
    "road_friction", "build_time_s", "lap_time_gain_s", "quasi_static_lap_time_s",
    "margin_to_quasi_static_s", "quasi_static_on_line_lap_time_s",
    "margin_to_quasi_static_on_line_s",
)  # fmt: skip
#: Its tables: the set-up's own solve beside a solve with free parameters, the parameters.
OCP_TABLES = ("baseline", "parameters")


if __name__ == "__main__":
    record()
    print(f"wrote {CATALOGUE}")
