"""The study file (TOML): vehicle, analysis, objectives, constraints, factors and design.

Everything is checked when the file is read, before any case runs: an unknown key, a
set-up parameter the car does not have, a level outside a parameter's allowed range or
an objective or constraint naming a metric the analysis does not give
(:mod:`fsae_mbs.studies.metric_names`) is one :class:`~fsae_mbs.errors.InputError`
naming the file and the key. Paths in the
file are relative to the file. See ``docs/studies.md`` for the format.
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fsae_mbs.errors import InputError, did_you_mean
from fsae_mbs.io.schema import Table, read_toml
from fsae_mbs.studies.analyses import AnalysisSpec, analysis_from_table
from fsae_mbs.studies.metric_names import check_study_metrics
from fsae_mbs.vehicle.folder import load_setup, load_vehicle
from fsae_mbs.vehicle.setup import DamperClicks

GOALS = ("minimise", "maximise", "target")
_GOAL_PREFIX = {"minimise": "min", "maximise": "max", "target": "target"}
DESIGNS = ("full_factorial", "one_at_a_time", "latin_hypercube", "sobol", "csv")
#: Operators of a constraint ``"METRIC OP NUMBER"``.
OPERATORS = {
    ">=": np.greater_equal,
    "<=": np.less_equal,
    ">": np.greater,
    "<": np.less,
    "==": np.equal,
}
_CONSTRAINT = re.compile(r"^\s*([A-Za-z_][\w.\-]*)\s*(?:(>=|<=|==|>|<)\s*(\S+))?\s*$")
_RANGE = re.compile(r"^\s*([^:]+):([^:]+):([^:]+)\s*$")
#: One damper adjuster as a numeric set-up key: ``front.damper_clicks.bump_low`` (0-5).
CLICK_FIELDS = ("bump_low", "bump_high", "rebound_low", "rebound_high")


@dataclass(frozen=True)
class Factor:
    """One varied quantity: one set-up key, or several linked keys set to the same value.

    Attributes
    ----------
    name : str
        The column name in the store (the key itself for a one-key factor).
    keys : tuple of str
        Dotted set-up keys (``"front.static_camber_deg"``) that take the level together.
    levels : tuple
        The values (file units of the keys); numbers, or strings for damper clicks.
    """

    name: str
    keys: tuple[str, ...]
    levels: tuple

    @property
    def numeric(self) -> bool:
        """True when every level is a number (a continuous design may sample between)."""
        return all(isinstance(v, int | float) and not isinstance(v, bool) for v in self.levels)

    @property
    def integer(self) -> bool:
        """True for damper-adjuster factors (``*.damper_clicks.bump_low``): whole clicks."""
        return all(key.count(".") == 2 for key in self.keys)

    @property
    def bounds(self) -> tuple[float, float]:
        """Lowest and highest level (numeric factors)."""
        return float(min(self.levels)), float(max(self.levels))

    def setup_values(self, value) -> dict[str, object]:
        """The set-up values of this factor at ``value``: ``{key: value}`` for each key."""
        return {key: value for key in self.keys}

    def from_unit(self, unit):
        """Factor values of points ``unit`` in [0, 1] (array): linear between the bounds;
        whole clicks equally likely for an integer factor."""
        low, high = self.bounds
        unit = np.asarray(unit, dtype=float)
        if self.integer:
            return np.clip(np.floor(low + unit * (high - low + 1.0)), low, high)
        return low + unit * (high - low)

    def to_unit(self, value):
        """The inverse of :meth:`from_unit` (click centres for an integer factor)."""
        low, high = self.bounds
        value = np.asarray(value, dtype=float)
        if self.integer:
            return (value - low + 0.5) / (high - low + 1.0)
        return (value - low) / (high - low)


def resolve_clicks(values: dict[str, object], base_setup: dict) -> dict[str, object]:
    """Set-up values with the adjuster keys (``front.damper_clicks.bump_low``: a number of
    clicks, rounded) folded into each axle's ``damper_clicks`` text, the other adjusters
    kept from the given ``front.damper_clicks`` or the base set-up (file form)."""
    adjusters: dict[str, dict[str, int]] = {}
    out = {}
    for key, value in values.items():
        if key.count(".") == 2:
            axle, _, field = key.split(".")
            adjusters.setdefault(axle, {})[field] = int(round(float(value)))
        else:
            out[key] = value
    for axle, fields in adjusters.items():
        clicks = DamperClicks.parse(
            out.get(f"{axle}.damper_clicks", base_setup[axle]["damper_clicks"])
        )
        out[f"{axle}.damper_clicks"] = str(dataclasses.replace(clicks, **fields))
    return out


@dataclass(frozen=True)
class Objective:
    """A figure to minimise, maximise or bring to a target (``|metric - target|``).

    Attributes
    ----------
    metric : str
        A key of the analysis's ``Outcome.metrics`` (``"lap_time_s"``, ``"lock_time_s.fl"``).
    goal : str
        ``"minimise"``, ``"maximise"`` or ``"target"``.
    target : float, optional
        The value to reach (``goal = "target"``), in the metric's unit.
    """

    metric: str
    goal: str = "minimise"
    target: float | None = None

    @property
    def name(self) -> str:
        """Column name: ``"min:lap_time_s"``, ``"max:..."``, ``"target:..."``."""
        return f"{_GOAL_PREFIX[self.goal]}:{self.metric}"

    def value(self, metrics: dict[str, float]) -> float:
        """The objective's value from a case's metrics (NaN when the metric is absent)."""
        value = metrics.get(self.metric, math.nan)
        if value is None:
            return math.nan
        if self.goal == "target":
            return abs(float(value) - float(self.target))
        return float(value)

    def score(self, value: float) -> float:
        """The value in a smaller-is-better sense (maximised objectives negated)."""
        return -value if self.goal == "maximise" else value


@dataclass(frozen=True)
class Constraint:
    """A condition a case must meet to count: ``"passed"`` or ``"METRIC OP NUMBER"``.

    A bare table name (``"min_fz_n >= 30"`` where the metrics hold ``min_fz_n.fl`` ...)
    must hold for every item of the table.
    """

    text: str
    metric: str
    operator: str | None = None
    bound: float | None = None

    @property
    def name(self) -> str:
        """Column name: the text without spaces."""
        return self.text.replace(" ", "")

    def holds(self, metrics: dict[str, float], passed: bool) -> bool:
        """Whether a case's metrics meet the constraint (False when the metric is absent)."""
        if self.metric == "passed" and self.operator is None:
            return bool(passed)
        values = _values_named(metrics, self.metric)
        if not values:
            return False
        if self.operator is None:
            return all(bool(v) for v in values)
        compare = OPERATORS[self.operator]
        return all(bool(compare(v, self.bound)) for v in values)


def _values_named(metrics: dict[str, float], name: str) -> list[float]:
    if name in metrics:
        return [metrics[name]]
    prefix = name + "."
    return [v for k, v in metrics.items() if k.startswith(prefix)]


@dataclass(frozen=True)
class Design:
    """How the cases are chosen from the factors.

    Attributes
    ----------
    kind : str
        One of :data:`DESIGNS`.
    samples : int
        Number of samples (Latin hypercube and Sobol).
    seed : int
        Seed of the random designs.
    file : Path, optional
        The CSV of cases (``kind = "csv"``): a header of factor names, one case a row.
    """

    kind: str = "full_factorial"
    samples: int = 0
    seed: int = 0
    file: Path | None = None


SURROGATES = ("mlp", "rbf", "quadratic")


@dataclass(frozen=True)
class OptimiseSpec:
    """The surrogate stage of an optimisation study (``[optimise]``, see
    ``docs/optimisation.md``).

    Attributes
    ----------
    surrogates : tuple of str
        Global approximations to train and cross-validate, of :data:`SURROGATES`.
    folds : int
        k of the k-fold cross-validation.
    spearman_limit : float
        An objective whose |Spearman rank correlation| with an earlier kept one exceeds
        this is dropped as redundant.
    pareto_samples : int
        Surrogate evaluations (a power of two: a Sobol sequence) for the Pareto set.
    confirm : int
        Designs picked from the surrogate's Pareto set and run on the full model.
    seed : int
        Seed of the folds, the networks and the large sample.
    """

    surrogates: tuple[str, ...] = SURROGATES
    folds: int = 5
    spearman_limit: float = 0.95
    pareto_samples: int = 2**20
    confirm: int = 6
    seed: int = 0


@dataclass(frozen=True)
class Study:
    """A set-up study, read and checked from its file by :func:`load_study`."""

    name: str
    source: Path
    vehicle_dir: Path
    base_setup: dict
    road_friction: float | None
    analysis: AnalysisSpec
    objectives: tuple[Objective, ...]
    constraints: tuple[Constraint, ...]
    factors: tuple[Factor, ...]
    design: Design
    description: str = ""
    time_limit_s: float | None = None
    retries: int = 1
    save_channels: bool = False
    optimise: OptimiseSpec = OptimiseSpec()

    def factor(self, name: str) -> Factor:
        """The factor called ``name``."""
        for factor in self.factors:
            if factor.name == name:
                return factor
        raise InputError(f"no factor '{name}' in the study", file=self.source, key=name)

    def setup_values(self, case: dict) -> dict[str, object]:
        """The dotted set-up values of a case ``{factor name: value}``."""
        values = {}
        for name, value in case.items():
            values.update(self.factor(name).setup_values(value))
        return resolve_clicks(values, self.base_setup)

    def base_value(self, factor: Factor):
        """The base set-up's value of a factor (its first key's)."""
        table, _, key = factor.keys[0].rpartition(".")
        data = self.base_setup[table] if table else self.base_setup
        return data[key]


# -- reading -----------------------------------------------------------------------------

_TOP_KEYS = (
    "schema_version",
    "name",
    "description",
    "vehicle",
    "analysis",
    "objectives",
    "constraints",
    "factors",
    "design",
    "run",
    "store",
    "optimise",
)


def load_study(path: str | Path) -> Study:
    """Read and check a study file.

    Raises
    ------
    InputError
        Naming the file and the key: unknown keys, missing tables, an unknown set-up
        parameter, a level outside its parameter's range, an unknown design or goal.
    """
    path = Path(path)
    return study_from_dict(read_toml(path), path)


def study_from_dict(data: dict, source: Path) -> Study:
    """Build and check a :class:`Study` from the parsed file (paths relative to ``source``)."""
    root = Table(data, source)
    root.known(*_TOP_KEYS)
    if root.integer("schema_version", default=None) != 1:
        root.fail("schema_version", "schema_version = 1 is required")
    folder = source.parent
    vehicle_dir, base, road = _vehicle(root.table("vehicle"), folder)
    factors = tuple(_factor(table, base) for table in root.tables("factors", default=[]))
    names = [f.name for f in factors]
    if len(set(names)) != len(names):
        root.fail("factors", "two factors share a name")
    design = _design(root.table("design", optional=True), folder, factors)
    if design.kind != "csv" and not factors:
        root.fail("factors", "a study needs at least one [[factors]] entry")
    objectives = tuple(_objective(table) for table in root.tables("objectives", default=[]))
    if not objectives:
        root.fail("objectives", "a study needs at least one [[objectives]] entry")
    texts = root.value("constraints", [])
    if not isinstance(texts, list):
        root.fail("constraints", "a list of 'METRIC' or 'METRIC OP NUMBER' strings is required")
    constraints = tuple(_constraint(text, i, source) for i, text in enumerate(texts))
    analysis = analysis_from_table(root.table("analysis").data, folder, source)
    check_study_metrics(analysis, objectives, constraints, source)
    run = root.table("run", optional=True)
    run.known("time_limit_s", "retries")
    store = root.table("store", optional=True)
    store.known("channels")
    return Study(
        name=root.string("name", default=source.stem),
        description=root.string("description", default=""),
        source=source,
        vehicle_dir=vehicle_dir,
        base_setup=base.to_dict(),
        road_friction=road,
        analysis=analysis,
        objectives=objectives,
        constraints=constraints,
        factors=factors,
        design=design,
        time_limit_s=run.positive("time_limit_s", default=None),
        retries=run.integer("retries", low=0, default=1),
        save_channels=store.boolean("channels", default=False),
        optimise=_optimise(root.table("optimise", optional=True)),
    )


def _vehicle(table: Table, folder: Path):
    """``[vehicle]``: the folder, the base set-up (the file's or the folder's) and the road."""
    table.known("folder", "setup", "road_friction")
    vehicle_dir = _path(table, "folder", folder)
    setup_file = table.string("setup", default=None)
    try:
        setup = None if setup_file is None else load_setup(_resolve(setup_file, folder))
        vehicle = load_vehicle(vehicle_dir, setup=setup)
    except InputError as error:
        table.fail("", f"the vehicle cannot be read: {error}")
    return vehicle_dir, vehicle.setup, table.number("road_friction", 0.0, 2.0, default=None)


def _optimise(table: Table) -> OptimiseSpec:
    default = OptimiseSpec()
    table.known(*(f.name for f in dataclasses.fields(OptimiseSpec)))
    surrogates = tuple(table.value("surrogates", default.surrogates))
    if not surrogates or any(name not in SURROGATES for name in surrogates):
        table.fail("surrogates", f"surrogates are some of {', '.join(SURROGATES)}")
    spec = OptimiseSpec(
        surrogates=surrogates,
        folds=table.integer("folds", low=2, default=default.folds),
        spearman_limit=table.fraction("spearman_limit", default=default.spearman_limit),
        pareto_samples=table.integer("pareto_samples", low=2, default=default.pareto_samples),
        confirm=table.integer("confirm", low=0, default=default.confirm),
        seed=table.integer("seed", default=default.seed),
    )
    if spec.pareto_samples & (spec.pareto_samples - 1):
        table.fail("pareto_samples", "a power of two is required")
    return spec


def _factor(table: Table, base) -> Factor:
    table.known("name", "key", "keys", "levels", "range")
    if table.has("key") == table.has("keys"):
        table.fail("key", "give exactly one of 'key' or 'keys'")
    which = "key" if table.has("key") else "keys"
    keys = (table.string("key"),) if which == "key" else tuple(table.value("keys"))
    known = base.parameter_names()
    known += [f"{axle}.damper_clicks.{f}" for axle in ("front", "rear") for f in CLICK_FIELDS]
    for key in keys:
        if key not in known:
            hint = did_you_mean(key, known)
            table.fail(which, f"unknown set-up parameter '{key}'{hint} (known: {', '.join(known)})")
    if table.has("levels") and table.has("range"):
        table.fail("range", "give 'levels' or 'range', not both")
    if table.has("range"):
        levels = table.parsed("range", _range)
    elif table.has("levels"):
        levels = tuple(table.value("levels"))
        if not levels:
            table.fail("levels", "no levels given")
    else:
        levels = ()
    factor = Factor(table.string("name", default=keys[0]), keys, levels)
    if factor.integer and not all(
        isinstance(v, int | float) and not isinstance(v, bool) and 0 <= v <= 5 for v in levels
    ):
        table.fail("levels", "damper adjuster levels are clicks 0-5")
    for level in levels:
        values = resolve_clicks(factor.setup_values(level), base.to_dict())
        check_setup_values(base, values, table.file, table.dotted("levels"))
    return factor


def check_setup_values(base, values: dict, source: Path, key: str) -> None:
    """Raise InputError naming ``source`` and ``key`` unless ``base.with_values(values)`` is
    a valid set-up (every value inside its parameter's range)."""
    try:
        base.with_values(values)
    except InputError as error:
        raise InputError(f"{values}: {error.problem} ({error.key})", file=source, key=key) from None


def _range(text) -> tuple[float, ...]:
    """``"low:high:n"``: n evenly spaced levels."""
    match = _RANGE.match(str(text))
    try:
        low, high, count = float(match[1]), float(match[2]), int(match[3])
    except (TypeError, ValueError):
        raise ValueError(f"'{text}' is not 'low:high:n'") from None
    if count < 2 or not (math.isfinite(low) and math.isfinite(high)) or low >= high:
        raise ValueError(f"'{text}' needs low < high and n >= 2")
    return tuple(float(v) for v in np.linspace(low, high, count))


def _objective(table: Table) -> Objective:
    table.known("metric", "goal", "target")
    metric = table.string("metric")
    goal = table.string("goal", default="minimise", choices=GOALS)
    target = table.number("target", default=None)
    if (goal == "target") != (target is not None):
        table.fail("target", "'target' goes with goal = \"target\"")
    return Objective(metric, goal, target)


def _constraint(text, index: int, source: Path) -> Constraint:
    """Entry ``index`` of the ``constraints`` list (also of a stored ``study.json``)."""
    key = f"constraints[{index}]"
    match = _CONSTRAINT.match(str(text))
    if match is None:
        raise InputError(f"'{text}' is not 'METRIC' or 'METRIC OP NUMBER'", file=source, key=key)
    metric, operator, bound = match.groups()
    if operator is not None:
        try:
            bound = float(bound)
        except ValueError:
            raise InputError(f"'{bound}' is not a number", file=source, key=key) from None
    return Constraint(str(text), metric, operator, bound)


def _design(table: Table, folder: Path, factors) -> Design:
    table.known("type", "samples", "seed", "file")
    kind = table.string("type", default="full_factorial", choices=DESIGNS)
    samples = 0
    if kind in ("latin_hypercube", "sobol"):
        samples = table.integer("samples", low=1)
        if kind == "sobol" and samples & (samples - 1):
            table.fail("samples", "a Sobol design takes a power of two samples (8, 16, 32, ...)")
    if kind != "csv":
        for i, factor in enumerate(factors):
            where = Table({}, table.file, f"factors[{i}].")
            if not factor.levels:
                where.fail("", "give 'levels' or 'range'")
            if kind in ("latin_hypercube", "sobol") and not factor.numeric:
                where.fail("levels", "a sampled design needs numeric levels")
    file = _path(table, "file", folder) if kind == "csv" else None
    return Design(kind, samples, table.integer("seed", default=0), file)


# -- small checks --------------------------------------------------------------------------


def _resolve(value, folder: Path) -> Path:
    path = Path(value).expanduser()
    return (path if path.is_absolute() else folder / path).resolve()


def _path(table: Table, key: str, folder: Path) -> Path:
    """The path ``key`` of ``table`` (relative to ``folder``); it must exist."""
    path = _resolve(table.string(key), folder)
    if not path.exists():
        table.fail(key, f"{path} not found")
    return path
