"""The study file (TOML): vehicle, analysis, objectives, constraints, factors and design.

Everything is checked when the file is read, before any case runs: an unknown key, a
set-up parameter the car does not have or a level outside a parameter's allowed range
is one :class:`~fsae_mbs.errors.InputError` naming the file and the key. Paths in the
file are relative to the file. See ``docs/studies.md`` for the format.
"""

from __future__ import annotations

import dataclasses
import math
import re
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fsae_mbs.errors import InputError
from fsae_mbs.studies.analyses import AnalysisSpec, analysis_from_table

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
    from fsae_mbs.vehicle.setup import DamperClicks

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

_TOP_KEYS = {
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
}


def load_study(path: str | Path) -> Study:
    """Read and check a study file.

    Raises
    ------
    InputError
        Naming the file and the key: unknown keys, missing tables, an unknown set-up
        parameter, a level outside its parameter's range, an unknown design or goal.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("study file not found", file=path)
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as error:
        raise InputError(f"not valid TOML: {error}", file=path) from None
    return study_from_dict(data, path)


def study_from_dict(data: dict, source: Path) -> Study:
    """Build and check a :class:`Study` from the parsed file (paths relative to ``source``)."""
    from fsae_mbs.io.vehicle_toml import load_setup, load_vehicle

    _known(data, _TOP_KEYS, source, "")
    if data.get("schema_version") != 1:
        raise InputError("schema_version = 1 is required", file=source, key="schema_version")
    folder = source.parent
    vehicle_table = _table(data, "vehicle", source)
    _known(vehicle_table, {"folder", "setup", "road_friction"}, source, "vehicle.")
    vehicle_dir = _path(vehicle_table, "folder", folder, source, "vehicle.")
    setup_file = vehicle_table.get("setup")
    try:
        if setup_file is None:
            vehicle = load_vehicle(vehicle_dir)
        else:
            vehicle = load_vehicle(vehicle_dir, setup=load_setup(_resolve(setup_file, folder)))
    except InputError as error:
        raise InputError(
            f"the vehicle cannot be read: {error}", file=source, key="vehicle"
        ) from None
    road = vehicle_table.get("road_friction")
    if road is not None:
        _finite(road, source, "vehicle.road_friction", low=0.0, high=2.0)
    base = vehicle.setup
    factors = tuple(
        _factor(table, i, base, source) for i, table in enumerate(_list(data, "factors", source))
    )
    names = [f.name for f in factors]
    if len(set(names)) != len(names):
        raise InputError("two factors share a name", file=source, key="factors")
    design = _design(data.get("design", {}), folder, source, factors)
    if design.kind != "csv" and not factors:
        raise InputError("a study needs at least one [[factors]] entry", file=source, key="factors")
    run = data.get("run", {})
    _known(run, {"time_limit_s", "retries"}, source, "run.")
    store = data.get("store", {})
    _known(store, {"channels"}, source, "store.")
    objectives = tuple(
        _objective(table, i, source) for i, table in enumerate(_list(data, "objectives", source))
    )
    if not objectives:
        raise InputError(
            "a study needs at least one [[objectives]] entry", file=source, key="objectives"
        )
    constraints = tuple(
        _constraint(text, i, source) for i, text in enumerate(data.get("constraints", []))
    )
    limit = run.get("time_limit_s")
    if limit is not None:
        _finite(limit, source, "run.time_limit_s", low=0.0)
    return Study(
        name=str(data.get("name", source.stem)),
        description=str(data.get("description", "")),
        source=source,
        vehicle_dir=vehicle_dir,
        base_setup=base.to_dict(),
        road_friction=None if road is None else float(road),
        analysis=analysis_from_table(_table(data, "analysis", source), folder, source),
        objectives=objectives,
        constraints=constraints,
        factors=factors,
        design=design,
        time_limit_s=None if limit is None else float(limit),
        retries=int(run.get("retries", 1)),
        save_channels=bool(store.get("channels", False)),
        optimise=_optimise(data.get("optimise", {}), source),
    )


def _optimise(table, source: Path) -> OptimiseSpec:
    if not isinstance(table, dict):
        raise InputError("[optimise] is a table", file=source, key="optimise")
    _known(table, {f.name for f in dataclasses.fields(OptimiseSpec)}, source, "optimise.")
    spec = OptimiseSpec(**{k: tuple(v) if isinstance(v, list) else v for k, v in table.items()})
    unknown = [name for name in spec.surrogates if name not in SURROGATES]
    if unknown or not spec.surrogates:
        raise InputError(
            f"surrogates are some of {', '.join(SURROGATES)}",
            file=source,
            key="optimise.surrogates",
        )
    for key, low in (("folds", 2), ("confirm", 0), ("pareto_samples", 2)):
        value = getattr(spec, key)
        if isinstance(value, bool) or not isinstance(value, int) or value < low:
            raise InputError(f"an integer >= {low} is required", file=source, key=f"optimise.{key}")
    if spec.pareto_samples & (spec.pareto_samples - 1):
        raise InputError("a power of two is required", file=source, key="optimise.pareto_samples")
    _finite(spec.spearman_limit, source, "optimise.spearman_limit", low=0.0, high=1.0)
    return spec


def _factor(table, index: int, base, source: Path) -> Factor:
    where = f"factors[{index}]."
    if not isinstance(table, dict):
        raise InputError("each [[factors]] entry is a table", file=source, key=where[:-1])
    _known(table, {"name", "key", "keys", "levels", "range"}, source, where)
    if ("key" in table) == ("keys" in table):
        raise InputError("give exactly one of 'key' or 'keys'", file=source, key=where + "key")
    keys = (table["key"],) if "key" in table else tuple(table["keys"])
    known = base.parameter_names()
    known += [f"{axle}.damper_clicks.{f}" for axle in ("front", "rear") for f in CLICK_FIELDS]
    for key in keys:
        if key not in known:
            raise InputError(
                f"unknown set-up parameter '{key}' (known: {', '.join(known)})",
                file=source,
                key=where + ("key" if "key" in table else "keys"),
            )
    if "levels" in table and "range" in table:
        raise InputError("give 'levels' or 'range', not both", file=source, key=where + "range")
    if "range" in table:
        levels = _range(table["range"], source, where + "range")
    elif "levels" in table:
        levels = tuple(table["levels"])
        if not levels:
            raise InputError("no levels given", file=source, key=where + "levels")
    else:
        levels = ()
    factor = Factor(str(table.get("name", keys[0])), keys, levels)
    if factor.integer and not all(
        isinstance(v, int | float) and not isinstance(v, bool) and 0 <= v <= 5 for v in levels
    ):
        raise InputError("damper adjuster levels are clicks 0-5", file=source, key=where + "levels")
    for level in levels:
        values = resolve_clicks(factor.setup_values(level), base.to_dict())
        check_setup_values(base, values, source, where + "levels")
    return factor


def check_setup_values(base, values: dict, source: Path, key: str) -> None:
    """Raise InputError naming ``source`` and ``key`` unless ``base.with_values(values)`` is
    a valid set-up (every value inside its parameter's range)."""
    try:
        base.with_values(values)
    except InputError as error:
        raise InputError(f"{values}: {error.problem} ({error.key})", file=source, key=key) from None


def _range(text, source: Path, key: str) -> tuple[float, ...]:
    match = _RANGE.match(str(text))
    try:
        low, high, count = float(match[1]), float(match[2]), int(match[3])
    except (TypeError, ValueError):
        raise InputError(f"'{text}' is not 'low:high:n'", file=source, key=key) from None
    if count < 2 or not (math.isfinite(low) and math.isfinite(high)) or low >= high:
        raise InputError(f"'{text}' needs low < high and n >= 2", file=source, key=key)
    return tuple(float(v) for v in np.linspace(low, high, count))


def _objective(table, index: int, source: Path) -> Objective:
    where = f"objectives[{index}]."
    if not isinstance(table, dict):
        raise InputError("each [[objectives]] entry is a table", file=source, key=where[:-1])
    _known(table, {"metric", "goal", "target"}, source, where)
    if not isinstance(table.get("metric"), str):
        raise InputError("missing metric name", file=source, key=where + "metric")
    goal = table.get("goal", "minimise")
    if goal not in GOALS:
        raise InputError(f"goal is one of {', '.join(GOALS)}", file=source, key=where + "goal")
    target = table.get("target")
    if (goal == "target") != (target is not None):
        raise InputError("'target' goes with goal = \"target\"", file=source, key=where + "target")
    if target is not None:
        _finite(target, source, where + "target")
    return Objective(table["metric"], goal, None if target is None else float(target))


def _constraint(text, index: int, source: Path) -> Constraint:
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


def _design(table, folder: Path, source: Path, factors) -> Design:
    _known(table, {"type", "samples", "seed", "file"}, source, "design.")
    kind = table.get("type", "full_factorial")
    if kind not in DESIGNS:
        raise InputError(
            f"design type is one of {', '.join(DESIGNS)}", file=source, key="design.type"
        )
    samples = table.get("samples", 0)
    if kind in ("latin_hypercube", "sobol"):
        if not isinstance(samples, int) or samples < 1:
            raise InputError("a positive integer is required", file=source, key="design.samples")
        if kind == "sobol" and samples & (samples - 1):
            raise InputError(
                "a Sobol design takes a power of two samples (8, 16, 32, ...)",
                file=source,
                key="design.samples",
            )
    if kind != "csv":
        for i, factor in enumerate(factors):
            if not factor.levels:
                raise InputError("give 'levels' or 'range'", file=source, key=f"factors[{i}]")
            if kind in ("latin_hypercube", "sobol") and not factor.numeric:
                raise InputError(
                    "a sampled design needs numeric levels", file=source, key=f"factors[{i}].levels"
                )
    file = _path(table, "file", folder, source, "design.") if kind == "csv" else None
    return Design(kind, int(samples), int(table.get("seed", 0)), file)


# -- small checks --------------------------------------------------------------------------


def _known(table: dict, known: set[str], source: Path, prefix: str) -> None:
    unknown = sorted(set(table) - known)
    if unknown:
        raise InputError(
            f"unknown key (known: {', '.join(sorted(known))})", file=source, key=prefix + unknown[0]
        )


def _table(data: dict, key: str, source: Path) -> dict:
    table = data.get(key)
    if not isinstance(table, dict):
        raise InputError(f"missing table [{key}]", file=source, key=key)
    return table


def _list(data: dict, key: str, source: Path) -> list:
    value = data.get(key, [])
    if not isinstance(value, list):
        raise InputError(f"[[{key}]] is a list of tables", file=source, key=key)
    return value


def _resolve(value, folder: Path) -> Path:
    path = Path(value).expanduser()
    return (path if path.is_absolute() else folder / path).resolve()


def _path(table: dict, key: str, folder: Path, source: Path, prefix: str) -> Path:
    if not isinstance(table.get(key), str):
        raise InputError("missing path", file=source, key=prefix + key)
    path = _resolve(table[key], folder)
    if not path.exists():
        raise InputError(f"{path} not found", file=source, key=prefix + key)
    return path


def _finite(value, source: Path, key: str, low=-math.inf, high=math.inf) -> None:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise InputError(f"{value!r} is not a finite number", file=source, key=key)
    if not low <= value <= high:
        raise InputError(f"{value} is outside [{low}, {high}]", file=source, key=key)
