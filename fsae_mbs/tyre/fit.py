"""Fit PAC2002 coefficients with SciPy's least squares, to targets or to measured forces.

Two kinds of fit share one solver (:func:`least_squares_fit`):

- :func:`fit_targets`: characteristic numbers of the curves (peak friction at a load,
  slip at the peak, cornering stiffness, inclination of peak grip, ...), each a
  :class:`Target` with a value and tolerance or an allowed range. This is how a
  plausible tyre is made when no test data exist. A TOML file describes the problem
  (:func:`load_problem`); ``fsae-mbs tyre-fit FILE.toml`` runs it and writes the
  ``.tir`` file.
- :func:`fit_forces`: measured forces (Fx, Fy at given Fz, kappa, alpha, gamma), the
  usual fit of a tyre-test data set.

Each residual is divided by its tolerance (targets) or by the mean load (forces);
``regularisation`` adds a weak pull of each fitted coefficient toward its start value
(relative to ``max(|start|, 0.1)``), so that coefficients the data do not pin stay
where they were put. Fitted values are rounded to ``digits`` significant digits.

Frame and signs: ISO-W, as :mod:`fsae_mbs.tyre.pac2002`. Lateral quantities are taken on
the ``alpha > 0`` side (``Fy < 0``), where a positive inclination leans the wheel top
toward the force; longitudinal ones on the driving side.

Target quantities (units in the name; inputs ``fz_n``, ``gamma_deg``, ``pressure_kpa``):

=================================  ======================================================
``lateral_peak_mu``                peak ``-Fy/Fz`` over alpha (pure side slip)
``lateral_peak_slip_deg``          slip angle of that peak
``longitudinal_peak_mu``           peak ``Fx/Fz`` over driving slip
``longitudinal_peak_slip``         slip ratio of that peak
``cornering_stiffness_n_per_rad``  ``|Kya|`` at zero slip
``slip_stiffness_n``               ``Kxk`` at zero slip
``best_inclination_deg``           inclination (ISO) of the highest lateral peak
``camber_drop``                    ``1 - mu_y(best + offset_deg) / mu_y(best)``
``camber_thrust_n``                ``Fy`` at zero slip and ``gamma_deg`` (ISO sign)
``loaded_radius_m``                loaded radius standing still
``vertical_stiffness_n_per_m``     vertical stiffness at the pressure
``relaxation_kappa_m``             longitudinal relaxation length
``relaxation_alpha_m``             lateral relaxation length
``rolling_resistance``             ``-My / (R0 Fz)`` at LONGVL
=================================  ======================================================

With ``relative_to_pressure_kpa`` a target is the ratio of the quantity at
``pressure_kpa`` to its value at that reference pressure.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

import numpy as np

from fsae_mbs.errors import InputError
from fsae_mbs.io.tir_writer import write_tir
from fsae_mbs.tyre.coefficients import SCALING_FACTORS
from fsae_mbs.tyre.pac2002 import Pac2002Tyre

DEG = math.pi / 180.0
_ALPHA = np.radians(np.linspace(0.0, 20.0, 201))
_KAPPA = np.linspace(0.0, 0.4, 201)
_GAMMA = np.radians(np.linspace(-6.0, 6.0, 49))


# -- what a target is ------------------------------------------------------------------
@dataclass(frozen=True)
class Target:
    """One characteristic number the fitted tyre should have.

    Attributes
    ----------
    quantity : str
        One of :data:`QUANTITIES` (see the module doc).
    fz_n : float
        Vertical load, N.
    value, tolerance : float or None
        Target value and the misfit that counts as one unit (residual scale).
    range : tuple of float or None
        Allowed interval instead of a value; the residual is the distance outside it
        over ``tolerance`` (default a tenth of the interval).
    gamma_deg : float
        Inclination (ISO), deg.
    pressure_kpa : float or None
        Inflation pressure, kPa (None: the file's INFLPRES).
    relative_to_pressure_kpa : float or None
        If given, the target is the ratio to the quantity at this pressure.
    offset_deg : float
        Inclination offset from the best one, for ``camber_drop``, deg.
    wording : str
        The target in words, for the report.
    """

    quantity: str
    fz_n: float = 1000.0
    value: float | None = None
    tolerance: float | None = None
    range: tuple[float, float] | None = None
    gamma_deg: float = 0.0
    pressure_kpa: float | None = None
    relative_to_pressure_kpa: float | None = None
    offset_deg: float = -3.0
    wording: str = ""

    def residual(self, achieved: float) -> float:
        """Misfit in tolerances (0 inside a range)."""
        if self.range is not None:
            low, high = self.range
            scale = self.tolerance or 0.1 * (high - low)
            return max(low - achieved, 0.0, achieved - high) / scale
        return (achieved - self.value) / self.tolerance

    def describe(self) -> str:
        """The target as text: the value, or the range."""
        if self.range is not None:
            return f"{self.range[0]:g} to {self.range[1]:g}"
        return f"{self.value:g} +- {self.tolerance:g}"


# -- measuring a tyre (grids refined by a parabola through the best three points) -------
def _parabola_peak(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    """(peak value, location) along the last axis; y may be 2-D (rows of curves)."""
    y = np.atleast_2d(y)
    i = np.clip(np.argmax(y, axis=-1), 1, y.shape[-1] - 2)
    rows = np.arange(y.shape[0])
    y0, y1, y2 = y[rows, i - 1], y[rows, i], y[rows, i + 1]
    denom = y0 - 2.0 * y1 + y2
    shift = np.where(denom == 0.0, 0.0, 0.5 * (y0 - y2) / np.where(denom == 0.0, 1.0, denom))
    peak = y1 - 0.25 * (y0 - y2) * shift
    where = x[i] + shift * (x[1] - x[0])
    return peak.squeeze(), where.squeeze()


def _pressure(target: Target, reference: bool = False) -> float | None:
    kpa = target.relative_to_pressure_kpa if reference else target.pressure_kpa
    return None if kpa is None else kpa * 1e3


def _lateral_peak(tyre, fz, gamma, pressure):
    return _parabola_peak(_ALPHA, -tyre.evaluate(fz, 0.0, _ALPHA, gamma, pressure=pressure).fy / fz)


def _longitudinal_peak(tyre, fz, gamma, pressure):
    return _parabola_peak(_KAPPA, tyre.evaluate(fz, _KAPPA, 0.0, gamma, pressure=pressure).fx / fz)


def _best_inclination(tyre, fz, pressure) -> float:
    fy = tyre.evaluate(fz, 0.0, _ALPHA[None, :], _GAMMA[:, None], pressure=pressure).fy
    peaks, _ = _parabola_peak(_ALPHA, -fy / fz)
    return float(_parabola_peak(_GAMMA, peaks)[1])


def _camber_drop(tyre, fz, pressure, offset_deg) -> float:
    best = _best_inclination(tyre, fz, pressure)
    at_best = _lateral_peak(tyre, fz, best, pressure)[0]
    away = _lateral_peak(tyre, fz, best + offset_deg * DEG, pressure)[0]
    return float(1.0 - away / at_best)


Measure = Callable[[Pac2002Tyre, float, float, "float | None", Target], float]

#: quantity name -> function(tyre, fz, gamma (rad), pressure (Pa or None), target)
QUANTITIES: dict[str, Measure] = {
    "lateral_peak_mu": lambda t, fz, g, p, _: float(_lateral_peak(t, fz, g, p)[0]),
    "lateral_peak_slip_deg": lambda t, fz, g, p, _: float(_lateral_peak(t, fz, g, p)[1]) / DEG,
    "longitudinal_peak_mu": lambda t, fz, g, p, _: float(_longitudinal_peak(t, fz, g, p)[0]),
    "longitudinal_peak_slip": lambda t, fz, g, p, _: float(_longitudinal_peak(t, fz, g, p)[1]),
    "cornering_stiffness_n_per_rad": lambda t, fz, g, p, _: abs(
        float(t.evaluate(fz, 0.0, 0.0, g, pressure=p).kya)
    ),
    "slip_stiffness_n": lambda t, fz, g, p, _: float(t.evaluate(fz, 0.0, 0.0, g, pressure=p).kxk),
    "best_inclination_deg": lambda t, fz, g, p, _: _best_inclination(t, fz, p) / DEG,
    "camber_drop": lambda t, fz, g, p, target: _camber_drop(t, fz, p, target.offset_deg),
    "camber_thrust_n": lambda t, fz, g, p, _: float(t.evaluate(fz, 0.0, 0.0, g, pressure=p).fy),
    "loaded_radius_m": lambda t, fz, g, p, _: float(t.loaded_radius(fz, p)),
    "vertical_stiffness_n_per_m": lambda t, fz, g, p, _: float(t.vertical_stiffness(p)),
    "relaxation_kappa_m": lambda t, fz, g, p, _: float(t.relaxation_lengths(fz, g, p)[0]),
    "relaxation_alpha_m": lambda t, fz, g, p, _: float(t.relaxation_lengths(fz, g, p)[1]),
    "rolling_resistance": lambda t, fz, g, p, _: float(
        -t.evaluate(fz, 0.0, 0.0, g, pressure=p).my / (t.unloaded_radius * fz)
    ),
}


def measure(tyre: Pac2002Tyre, target: Target) -> float:
    """The value of ``target.quantity`` for ``tyre`` (a ratio if relative to a pressure)."""
    function = QUANTITIES[target.quantity]
    gamma = target.gamma_deg * DEG
    value = function(tyre, target.fz_n, gamma, _pressure(target), target)
    if target.relative_to_pressure_kpa is None:
        return value
    return value / function(tyre, target.fz_n, gamma, _pressure(target, reference=True), target)


# -- the solver --------------------------------------------------------------------------
@dataclass(frozen=True)
class TyreModel:
    """What the coefficients alone do not say: equation set, USE_MODE, fitted side."""

    fittyp: int = 6
    use_mode: int = 4
    tyre_side: str = "SYMMETRIC"

    def tyre(self, coefficients: Mapping[str, float]) -> Pac2002Tyre:
        """The tyre of a full coefficient set."""
        return Pac2002Tyre.from_coefficients(
            dict(coefficients), self.fittyp, self.tyre_side, self.use_mode
        )


@dataclass(frozen=True)
class FitResult:
    """Outcome of a fit.

    Attributes
    ----------
    coefficients : dict
        Fixed and fitted coefficients together (fitted ones rounded), SI.
    fitted : dict
        The fitted coefficients only.
    tyre : Pac2002Tyre
        The tyre of ``coefficients``.
    success : bool
        SciPy's convergence flag.
    message : str
        SciPy's message.
    evaluations : int
        Residual evaluations used.
    cost : float
        Half the sum of squared residuals at the solution.
    """

    coefficients: dict[str, float]
    fitted: dict[str, float]
    tyre: Pac2002Tyre
    success: bool
    message: str
    evaluations: int
    cost: float


def _round(value: float, digits: int | None) -> float:
    return float(value) if digits is None or value == 0.0 else float(f"{value:.{digits}g}")


def least_squares_fit(
    residuals_of: Callable[[Pac2002Tyre], np.ndarray],
    fixed: Mapping[str, float],
    start: Mapping[str, float],
    *,
    model: TyreModel = TyreModel(),
    bounds: Mapping[str, tuple[float, float]] | None = None,
    regularisation: float = 0.0,
    max_evaluations: int = 400,
    digits: int | None = 6,
) -> FitResult:
    """Adjust the ``start`` coefficients so that ``residuals_of(tyre)`` is least.

    Parameters
    ----------
    residuals_of : callable
        Tyre -> 1-D array of scaled residuals.
    fixed : mapping
        Coefficients held constant (upper-case names, SI).
    start : mapping
        Coefficients to fit, at their starting values.
    model : TyreModel
        Equation set, USE_MODE and side of the tyre.
    bounds : mapping, optional
        Name -> (low, high) for some fitted coefficients.
    regularisation : float
        Weight of the pull toward the start values (0: none).
    max_evaluations : int
        Limit of residual evaluations.
    digits : int or None
        Significant digits the fitted values are rounded to (None: not rounded).
    """
    from scipy.optimize import least_squares  # lazy: scipy

    bounds = dict(bounds or {})
    names = list(start)
    unknown = sorted(set(bounds) - set(names))
    if unknown:
        raise InputError(f"bounds for coefficients that are not fitted: {', '.join(unknown)}")
    x0 = np.array([float(start[k]) for k in names])
    low = np.array([bounds.get(k, (-np.inf, np.inf))[0] for k in names], dtype=float)
    high = np.array([bounds.get(k, (-np.inf, np.inf))[1] for k in names], dtype=float)
    outside = [k for k, x, a, b in zip(names, x0, low, high, strict=True) if not a <= x <= b]
    if outside:
        raise InputError(f"start values outside their bounds: {', '.join(outside)}")
    scale = np.maximum(np.abs(x0), 0.1)

    def residuals(x: np.ndarray) -> np.ndarray:
        tyre = model.tyre({**fixed, **dict(zip(names, x, strict=True))})
        pull = regularisation * (x - x0) / scale if regularisation else np.empty(0)
        return np.concatenate([np.asarray(residuals_of(tyre), dtype=float), pull])

    result = least_squares(
        residuals, x0, bounds=(low, high), x_scale="jac", max_nfev=max_evaluations
    )
    fitted = {k: _round(v, digits) for k, v in zip(names, result.x, strict=True)}
    coefficients = {**fixed, **fitted}
    return FitResult(
        coefficients,
        fitted,
        model.tyre(coefficients),
        bool(result.success),
        str(result.message),
        int(result.nfev),
        float(result.cost),
    )


class ForceData(NamedTuple):
    """Measured steady-state forces (ISO-W, SI), one entry per point.

    ``fx`` or ``fy`` may be None when that force was not measured.
    """

    fz: np.ndarray
    kappa: np.ndarray
    alpha: np.ndarray
    gamma: np.ndarray
    fx: np.ndarray | None = None
    fy: np.ndarray | None = None
    pressure: np.ndarray | None = None


def fit_forces(
    data: ForceData,
    fixed: Mapping[str, float],
    start: Mapping[str, float],
    **options,
) -> FitResult:
    """Fit coefficients to measured forces; residuals are force errors over the mean load.

    ``options`` are those of :func:`least_squares_fit` (model, bounds, regularisation,
    max_evaluations, digits).
    """
    if data.fx is None and data.fy is None:
        raise InputError("force data without fx and fy: nothing to fit")
    load_scale = float(np.mean(data.fz))

    def residuals_of(tyre: Pac2002Tyre) -> np.ndarray:
        out = tyre.evaluate(data.fz, data.kappa, data.alpha, data.gamma, pressure=data.pressure)
        parts = [(out.fx - data.fx)] if data.fx is not None else []
        parts += [(out.fy - data.fy)] if data.fy is not None else []
        return np.concatenate([np.ravel(p) for p in parts]) / load_scale

    return least_squares_fit(residuals_of, fixed, start, **options)


# -- a targets problem from TOML -------------------------------------------------------
@dataclass(frozen=True)
class FitProblem:
    """A fit to targets, as a TOML file describes it (see :func:`load_problem`)."""

    fixed: dict[str, float]
    start: dict[str, float]
    targets: tuple[Target, ...]
    model: TyreModel = TyreModel()
    bounds: dict[str, tuple[float, float]] = field(default_factory=dict)
    regularisation: float = 0.05
    max_evaluations: int = 400
    title: str = ""
    comments: dict[str, str] = field(default_factory=dict)
    pressure_model: bool = True
    output: Path | None = None
    source: Path | None = None


def fit_targets(problem: FitProblem) -> FitResult:
    """Fit ``problem.start`` so that the tyre meets ``problem.targets``."""

    def residuals_of(tyre: Pac2002Tyre) -> np.ndarray:
        return np.array([t.residual(measure(tyre, t)) for t in problem.targets])

    return least_squares_fit(
        residuals_of,
        problem.fixed,
        problem.start,
        model=problem.model,
        bounds=problem.bounds,
        regularisation=problem.regularisation,
        max_evaluations=problem.max_evaluations,
    )


def _numbers(table: object, file: Path, key: str) -> dict[str, float]:
    if not isinstance(table, dict):
        raise InputError("must be a table of coefficient = number", file=file, key=key)
    out = {}
    for name, value in table.items():
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise InputError(f"must be a number, found {value!r}", file=file, key=f"{key}.{name}")
        out[name.upper()] = float(value)
    return out


def _target(entry: object, file: Path, key: str) -> Target:
    if not isinstance(entry, dict):
        raise InputError("each [[targets]] entry must be a table", file=file, key=key)
    known = set(Target.__dataclass_fields__)
    extra = sorted(set(entry) - known)
    if extra:
        raise InputError(f"unknown key(s) {', '.join(extra)}", file=file, key=key)
    if entry.get("quantity") not in QUANTITIES:
        raise InputError(
            f"quantity must be one of {', '.join(QUANTITIES)}", file=file, key=f"{key}.quantity"
        )
    has_value = "value" in entry and "tolerance" in entry
    if has_value == ("range" in entry):
        raise InputError("give either value and tolerance, or range", file=file, key=key)
    values = dict(entry)
    if "range" in values:
        low, high = values["range"]
        if not low < high:
            raise InputError("range must be [low, high] with low < high", file, f"{key}.range")
        values["range"] = (float(low), float(high))
    if has_value and not values["tolerance"] > 0:
        raise InputError("tolerance must be > 0", file=file, key=f"{key}.tolerance")
    return Target(**values)


def load_problem(path: str | Path) -> FitProblem:
    """Read a fit problem from TOML.

    Layout (``schema_version = 1``)::

        title = "comment lines for the top of the .tir file"
        output = "tyre.tir"               # default output, relative to this file
        [model]      fittyp = 6, use_mode = 14, tyre_side = "SYMMETRIC", pressure_model = true
        [fit]        regularisation = 0.05, max_evaluations = 400
        [fixed]      COEFFICIENT = number ...   (SI units)
        [start]      COEFFICIENT = number ...   (the fitted ones)
        [bounds]     COEFFICIENT = [low, high]
        [comments]   COEFFICIENT = "end-of-line comment in the .tir file"
        [[targets]]  quantity, fz_n, value + tolerance or range, gamma_deg, pressure_kpa,
                     relative_to_pressure_kpa, offset_deg, wording

    Raises
    ------
    InputError
        Naming the file and key of anything missing or malformed.
    """
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as error:
        raise InputError(f"cannot read file: {error.strerror}", file=path) from error
    except tomllib.TOMLDecodeError as error:
        raise InputError(f"not valid TOML: {error}", file=path) from None
    if data.get("schema_version") != 1:
        raise InputError("only schema_version = 1 is understood", path, "schema_version")
    for key in ("fixed", "start", "targets"):
        if key not in data:
            raise InputError("missing", file=path, key=key)
    fixed = _numbers(data["fixed"], path, "fixed")
    start = _numbers(data["start"], path, "start")
    both = sorted(set(fixed) & set(start))
    if both:
        raise InputError(f"both fixed and fitted: {', '.join(both)}", file=path, key="start")
    bounds = {}
    for name, pair in data.get("bounds", {}).items():
        if not (isinstance(pair, list) and len(pair) == 2):
            raise InputError("must be [low, high]", file=path, key=f"bounds.{name}")
        bounds[name.upper()] = (float(pair[0]), float(pair[1]))
    model = data.get("model", {})
    settings = data.get("fit", {})
    output = data.get("output")
    return FitProblem(
        fixed=fixed,
        start=start,
        targets=tuple(
            _target(entry, path, f"targets[{i}]") for i, entry in enumerate(data["targets"])
        ),
        model=TyreModel(
            int(model.get("fittyp", 6)),
            int(model.get("use_mode", 4)),
            str(model.get("tyre_side", "SYMMETRIC")).upper(),
        ),
        bounds=bounds,
        regularisation=float(settings.get("regularisation", 0.05)),
        max_evaluations=int(settings.get("max_evaluations", 400)),
        title=str(data.get("title", "")),
        comments={k.upper(): str(v) for k, v in data.get("comments", {}).items()},
        pressure_model=bool(model.get("pressure_model", True)),
        output=None if output is None else path.parent / output,
        source=path,
    )


def report(tyre: Pac2002Tyre, targets: tuple[Target, ...]) -> list[tuple[str, str, str]]:
    """(target in words, target, achieved) rows: a Markdown-ready table."""
    return [(t.wording or t.quantity, t.describe(), f"{measure(tyre, t):.5g}") for t in targets]


def run(
    path: str | Path, out: str | Path | None = None, no_fit: bool = False
) -> tuple[Path, list[tuple[str, str, str]], FitResult | None]:
    """Fit the problem of a TOML file and write the ``.tir``; returns (path, rows, result).

    ``out`` defaults to the problem's ``output``; ``no_fit`` writes the start values.
    """
    problem = load_problem(path)
    target = out if out is not None else problem.output
    if target is None:
        raise InputError("no output file: give --out or 'output' in the file", file=path)
    result = None if no_fit else fit_targets(problem)
    coefficients = {**problem.fixed, **problem.start} if result is None else result.coefficients
    scaling = {name: 1.0 for name in SCALING_FACTORS if name != "LMP"}  # as Adams writes them
    coefficients = {**scaling, **coefficients}
    written = write_tir(
        target,
        coefficients,
        fittyp=problem.model.fittyp,
        tyre_side=problem.model.tyre_side,
        use_mode=problem.model.use_mode,
        pressure_model=problem.pressure_model,
        title=problem.title,
        comments=problem.comments,
    )
    rows = report(Pac2002Tyre.from_tir(written), problem.targets)
    return written, rows, result
