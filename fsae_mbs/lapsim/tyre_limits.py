"""Peak-force tables of a tyre over load and inclination, for the quasi-static lap.

Frame: the tyre's ISO-W wheel axes (x along the wheel heading, y left, z up). The tyre
is any object with the vectorised ``evaluate(fz=, kappa=, alpha=, gamma=, vx=,
pressure=)`` of :class:`fsae_mbs.tyre.Pac2002Tyre` returning ``.fx`` and ``.fy``.

The pure-slip curves ``Fy(alpha)`` (kappa = 0) and ``Fx(kappa)`` (alpha = 0) are
evaluated once on a grid of vertical load and inclination angle; their positive and
negative peaks (refined by a parabola through the three samples around the discrete
peak, and one more tyre evaluation there) are interpolated as friction coefficients
``peak / Fz``, bilinearly in load and inclination (the Magic Formula's peak friction is
linear in the load change, so this is close to exact), then multiplied by the load. The
a given force can be found by interpolation too.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from collections import OrderedDict
from dataclasses import dataclass, field, fields
from functools import cache
from pathlib import Path

import numpy as np

from fsae_mbs._cache import cache_folder
from fsae_mbs.tyre.pac2002 import Pac2002Tyre

N_LOADS = 33  #: load nodes from 0 to the table's largest load
INCLINATION_LIMIT_RAD = np.radians(10.0)  #: table spans +- this inclination
N_INCLINATIONS = 21
SLIP_ANGLE_LIMIT_RAD = 0.40  #: slip angles sampled in +- this range
N_SLIP_ANGLES = 81
SLIP_RATIO_LIMIT = 0.40  #: slip ratios sampled in +- this range
N_SLIP_RATIOS = 81
N_USE = 41  #: nodes of the inverse tables, force / peak from -1 to 1
CACHE_SIZE = 16  #: tables kept in memory by :func:`cached_tyre_limits` (about 1 MB each)
# tables kept on disk: fsae_mbs._cache.cache_folder("tyre_limits") ($FSAE_MBS_CACHE, "off":
# none kept; default ~/.cache/fsae_mbs/tyre_limits)
_CACHE: OrderedDict = OrderedDict()


@dataclass(frozen=True, eq=False)
class TyreLimits:
    """Pure-slip curves and peaks of one tyre at one pressure, over (load, inclination).

    Attributes
    ----------
    loads_n : ndarray, shape (nf,)
        Uniform load grid from 0, N.
    inclinations_rad : ndarray, shape (ng,)
        Uniform ISO inclination grid, rad.
    slip_angles_rad, slip_ratios : ndarray
        Slip samples of the curves.
    fy_curves, fx_curves : ndarray, shape (nf, ng, n_slip)
        Pure-slip lateral force against slip angle and longitudinal force against slip
        ratio, N.
    fy_peak_positive, fy_peak_negative : ndarray, shape (nf, ng)
        Largest ``Fy`` and largest ``-Fy`` over slip angle, N (both >= 0).
    fx_peak_traction, fx_peak_braking : ndarray, shape (nf, ng)
        Largest ``Fx`` and largest ``-Fx`` over slip ratio, N (both >= 0).
    """

    loads_n: np.ndarray
    inclinations_rad: np.ndarray
    slip_angles_rad: np.ndarray
    slip_ratios: np.ndarray
    fy_curves: np.ndarray
    fx_curves: np.ndarray
    fy_peak_positive: np.ndarray
    fy_peak_negative: np.ndarray
    fx_peak_traction: np.ndarray
    fx_peak_braking: np.ndarray
    slip_angle_by_use: np.ndarray = field(repr=False, default=None)
    slip_ratio_by_use: np.ndarray = field(repr=False, default=None)

    def __post_init__(self):
        friction = {}
        for name in ("fy_peak_positive", "fy_peak_negative", "fx_peak_traction", "fx_peak_braking"):
            table = getattr(self, name)
            mu = table / _evaluation_loads(self.loads_n)[:, None]
            friction[name] = mu
        object.__setattr__(self, "_friction", friction)
        if self.slip_angle_by_use is None:
            object.__setattr__(
                self,
                "slip_angle_by_use",
                _inverse_table(
                    self.fy_curves,
                    self.slip_angles_rad,
                    self.fy_peak_positive,
                    self.fy_peak_negative,
                ),
            )
            object.__setattr__(
                self,
                "slip_ratio_by_use",
                _inverse_table(
                    self.fx_curves, self.slip_ratios, self.fx_peak_traction, self.fx_peak_braking
                ),
            )

    @classmethod
    def build(cls, tyre, pressure_pa: float | None, max_load_n: float) -> TyreLimits:
        """Evaluate ``tyre`` over the grid (vectorised) and find the peaks.

        Parameters
        ----------
        tyre : object with ``evaluate``
            The tyre (road friction already applied).
        pressure_pa : float or None
            Inflation pressure passed to the tyre, Pa.
        max_load_n : float
            Largest vertical load of the table, N (loads above are clamped to it).
        """
        loads = np.linspace(0.0, max_load_n, N_LOADS)
        gammas = np.linspace(-INCLINATION_LIMIT_RAD, INCLINATION_LIMIT_RAD, N_INCLINATIONS)
        alphas = np.linspace(-SLIP_ANGLE_LIMIT_RAD, SLIP_ANGLE_LIMIT_RAD, N_SLIP_ANGLES)
        kappas = np.linspace(-SLIP_RATIO_LIMIT, SLIP_RATIO_LIMIT, N_SLIP_RATIOS)
        # the first node stands for a vanishing load: its friction is that of a light tyre
        fz, gamma = _evaluation_loads(loads)[:, None, None], gammas[None, :, None]

        def lateral(alpha):
            out = tyre.evaluate(fz=fz, kappa=0.0, alpha=alpha, gamma=gamma, pressure=pressure_pa)
            return _as_array(out.fy, np.broadcast_shapes(fz.shape, gamma.shape, np.shape(alpha)))

        def longitudinal(kappa):
            out = tyre.evaluate(fz=fz, kappa=kappa, alpha=0.0, gamma=gamma, pressure=pressure_pa)
            return _as_array(out.fx, np.broadcast_shapes(fz.shape, gamma.shape, np.shape(kappa)))

        fy, fx = lateral(alphas), longitudinal(kappas)
        return cls(
            loads,
            gammas,
            alphas,
            kappas,
            fy,
            fx,
            _refined_peak(fy, alphas, lateral, 1.0),
            _refined_peak(fy, alphas, lateral, -1.0),
            _refined_peak(fx, kappas, longitudinal, 1.0),
            _refined_peak(fx, kappas, longitudinal, -1.0),
        )

    # -- peaks ----------------------------------------------------------------------
    def lateral_peak_n(self, fz, gamma, positive) -> np.ndarray:
        """Largest lateral force in the direction asked, N (>= 0).

        Parameters
        ----------
        fz, gamma : array_like
            Load, N, and ISO inclination, rad (broadcast together).
        positive : bool or array of bool
            True for the peak of +Fy (tyre's +y, left), False for -Fy.
        """
        weights = self._weights(fz, gamma)
        return np.where(
            positive,
            self._peak("fy_peak_positive", weights),
            self._peak("fy_peak_negative", weights),
        )

    def traction_peak_n(self, fz, gamma) -> np.ndarray:
        """Largest driving force (+Fx), N."""
        return self._peak("fx_peak_traction", self._weights(fz, gamma))

    def braking_peak_n(self, fz, gamma) -> np.ndarray:
        """Largest braking force (-Fx, returned >= 0), N."""
        return self._peak("fx_peak_braking", self._weights(fz, gamma))

    # -- slips ----------------------------------------------------------------------
    def slip_angle_for(self, fz, gamma, fy) -> np.ndarray:
        """Slip angle that gives lateral force ``fy`` on the pure-slip curve, rad.

        Found on the stable branch between the negative and positive peaks, interpolated
        in (load, inclination, force / peak); forces beyond a peak give that peak's slip.
        """
        weights = self._weights(fz, gamma)
        peaks = (self._peak("fy_peak_positive", weights), self._peak("fy_peak_negative", weights))
        return _slip_lookup(self.slip_angle_by_use, weights, fy, peaks)

    def slip_ratio_for(self, fz, gamma, fx) -> np.ndarray:
        """Slip ratio that gives longitudinal force ``fx`` on the pure-slip curve, -."""
        weights = self._weights(fz, gamma)
        peaks = (self._peak("fx_peak_traction", weights), self._peak("fx_peak_braking", weights))
        return _slip_lookup(self.slip_ratio_by_use, weights, fx, peaks)

    # -- internals ------------------------------------------------------------------
    def _weights(self, fz, gamma):
        fz, gamma = np.broadcast_arrays(np.asarray(fz, float), np.asarray(gamma, float))
        i, fi = _grid_index(self.loads_n, fz)
        j, fj = _grid_index(self.inclinations_rad, gamma)
        load = np.clip(fz, 0.0, self.loads_n[-1])
        return i, fi, j, fj, load

    def _peak(self, name: str, weights) -> np.ndarray:
        """A peak force: interpolated friction coefficient times the load, N."""
        return _bilinear(self._friction[name], weights) * weights[4]


class CornerPeaks:
    """The peak tables of several tyres (one per corner) stacked for one look-up.

    Gives the same numbers as each tyre's :meth:`TyreLimits.lateral_peak_n`,
    :meth:`~TyreLimits.traction_peak_n` and :meth:`~TyreLimits.braking_peak_n` (the same
    bilinear interpolation of friction times load), with the load and inclination weights
    found once for all corners and all three peaks, and flat indices into the stacked
    tables.

    Parameters
    ----------
    limits : sequence of TyreLimits
        One per corner, on the same (load, inclination) grid.
    """

    def __init__(self, limits):
        first = limits[0]
        for other in limits[1:]:
            same = np.array_equal(other.loads_n, first.loads_n) and np.array_equal(
                other.inclinations_rad, first.inclinations_rad
            )
            if not same:
                raise ValueError("CornerPeaks needs tables on one (load, inclination) grid")
        self.loads_n, self.inclinations_rad = first.loads_n, first.inclinations_rad
        mu = [lim._friction for lim in limits]
        # lateral: corner c, +Fy (0) or -Fy (1) -> block 2 c + direction
        self._lateral = np.stack(
            [m[name] for m in mu for name in ("fy_peak_positive", "fy_peak_negative")]
        ).ravel()
        self._traction = np.stack([m["fx_peak_traction"] for m in mu]).ravel()
        self._braking = np.stack([m["fx_peak_braking"] for m in mu]).ravel()
        self._corners = np.arange(len(limits))
        #: The largest friction coefficient of any peak of any tyre (a bound of the grip).
        self.mu_max = float(max(t.max() for t in (self._lateral, self._traction, self._braking)))

    def weights(self, fz, gamma):
        """Grid weights of loads and inclinations of shape ``(n_corners, ...)``."""
        fz, gamma = np.broadcast_arrays(np.asarray(fz, float), np.asarray(gamma, float))
        i, fi = _grid_index(self.loads_n, fz)
        j, fj = _grid_index(self.inclinations_rad, gamma)
        load = np.clip(fz, 0.0, self.loads_n[-1])
        corner = self._corners.reshape((-1,) + (1,) * (fz.ndim - 1))
        return i * self.inclinations_rad.size + j, fi, fj, load, corner

    def lateral_n(self, weights, positive) -> np.ndarray:
        """Largest +Fy where ``positive``, else largest -Fy, of each corner, N (>= 0)."""
        block = 2 * weights[4] + np.where(positive, 0, 1)
        return self._look_up(self._lateral, block, weights)

    def traction_n(self, weights) -> np.ndarray:
        """Largest driving force of each corner, N."""
        return self._look_up(self._traction, weights[4], weights)

    def braking_n(self, weights) -> np.ndarray:
        """Largest braking force of each corner (>= 0), N."""
        return self._look_up(self._braking, weights[4], weights)

    def _look_up(self, flat_table, block, weights) -> np.ndarray:
        cell, fi, fj, load, _ = weights
        ng = self.inclinations_rad.size
        base = block * (self.loads_n.size * ng) + cell
        t00, t01 = flat_table.take(base), flat_table.take(base + 1)
        t10, t11 = flat_table.take(base + ng), flat_table.take(base + ng + 1)
        low, high = t00 + (t01 - t00) * fj, t10 + (t11 - t10) * fj
        return (low + (high - low) * fi) * load


def cached_tyre_limits(tyre, pressure_pa: float | None, max_load_n: float) -> TyreLimits:
    """:meth:`TyreLimits.build`, reused while tyre, pressure and largest load are the same.

    A set-up study changes the tables only through the tyre pressure (and the road,
    which scales the tyre's coefficients), so most new set-ups find theirs here. Tyres
    are matched by their content (:func:`tyre_fingerprint`); a tyre without one is built
    every time. The last :data:`CACHE_SIZE` tables are kept in memory, read-only, and
    every table on disk (:func:`~fsae_mbs._cache.cache_folder`), so that a new process (a
    study's case, a ``fsae-mbs lap`` command) finds it too. The disk key also holds a hash
    of the tyre model's and this module's source, so changed code never reads old tables.
    """
    fingerprint = tyre_fingerprint(tyre)
    if fingerprint is None:
        return TyreLimits.build(tyre, pressure_pa, max_load_n)
    grid = (N_LOADS, INCLINATION_LIMIT_RAD, N_INCLINATIONS, SLIP_ANGLE_LIMIT_RAD,
            N_SLIP_ANGLES, SLIP_RATIO_LIMIT, N_SLIP_RATIOS, N_USE)  # fmt: skip
    key = (fingerprint, pressure_pa, float(max_load_n), grid)
    limits = _CACHE.get(key)
    if limits is None:
        path = _disk_path(key)
        limits = _read(path) if path is not None else None
        if limits is None:
            limits = TyreLimits.build(tyre, pressure_pa, max_load_n)
            if path is not None:
                _write(path, limits)
        _freeze(limits)
        _CACHE[key] = limits
        while len(_CACHE) > CACHE_SIZE:
            _CACHE.popitem(last=False)
    _CACHE.move_to_end(key)
    return limits


def _freeze(limits: TyreLimits) -> None:
    for value in [*vars(limits).values(), *limits._friction.values()]:
        if isinstance(value, np.ndarray):
            value.flags.writeable = False


def _disk_path(key) -> Path | None:
    """Where the tables of ``key`` are kept on disk, or None when the disk cache is off."""
    folder = cache_folder("tyre_limits")
    if folder is None:
        return None
    text = repr((key, _code_hash(), np.__version__))
    return folder / (hashlib.sha256(text.encode()).hexdigest()[:32] + ".npz")


@cache
def _code_hash() -> str:
    """SHA-256 of the source of the tyre model and of this module."""
    digest = hashlib.sha256()
    tyre_folder = Path(__file__).resolve().parents[1] / "tyre"
    for path in [*sorted(tyre_folder.glob("*.py")), Path(__file__).resolve()]:
        digest.update(path.read_bytes())
    return digest.hexdigest()


def _read(path: Path) -> TyreLimits | None:
    """The tables stored at ``path``; None when absent or unreadable (then rebuilt)."""
    try:
        with np.load(path) as data:
            return TyreLimits(**{f.name: data[f.name] for f in fields(TyreLimits)})
    except (OSError, KeyError, ValueError):
        return None


def _write(path: Path, limits: TyreLimits) -> None:
    """Store the tables at ``path`` (through a temporary file; no error if it cannot)."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle, temporary = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
        with os.fdopen(handle, "wb") as stream:
            np.savez(stream, **{f.name: getattr(limits, f.name) for f in fields(TyreLimits)})
        os.replace(temporary, path)
    except OSError:
        return


def tyre_fingerprint(tyre) -> tuple | None:
    """What decides a :class:`~fsae_mbs.tyre.Pac2002Tyre`'s forces, as a hashable key.

    Every coefficient (road friction is in LMUX/LMUY), the formula version, the use mode,
    the pressure model and the side it is mounted on; None for any other kind of tyre.
    """
    if type(tyre) is not Pac2002Tyre:
        return None
    return (
        tuple(sorted(tyre.coefficients.items())),
        tyre.fittyp,
        tyre.use_mode,
        tyre.has_pressure_model,
        tyre.tyre_side,
        tyre.mirrored,
    )


def _evaluation_loads(loads: np.ndarray) -> np.ndarray:
    """The load grid with its zero node replaced by a small load (1e-4 of the largest)."""
    return np.maximum(loads, 1e-4 * loads[-1])


def _as_array(values, shape) -> np.ndarray:
    return np.broadcast_to(np.asarray(values, dtype=float), shape).copy()


def _refined_peak(curves: np.ndarray, slips: np.ndarray, evaluate, sign: float) -> np.ndarray:
    """Peak of ``sign * curve`` along the last axis (>= 0).

    The slip of the peak is refined by a parabola through the three samples around the
    discrete peak, and the tyre is evaluated there once more.
    """
    curves = sign * curves
    k = np.clip(np.argmax(curves, axis=-1), 1, curves.shape[-1] - 2)
    left = np.take_along_axis(curves, (k - 1)[..., None], -1)[..., 0]
    mid = np.take_along_axis(curves, k[..., None], -1)[..., 0]
    right = np.take_along_axis(curves, (k + 1)[..., None], -1)[..., 0]
    curvature = left - 2.0 * mid + right
    safe = np.where(curvature < 0.0, curvature, -1.0)
    offset = np.clip(np.where(curvature < 0.0, 0.5 * (left - right) / safe, 0.0), -1.0, 1.0)
    slip = slips[k] + offset * (slips[1] - slips[0])
    refined = sign * evaluate(slip[..., None])[..., 0]
    return np.maximum(np.maximum(refined, curves.max(axis=-1)), 0.0)


def _grid_index(grid: np.ndarray, values: np.ndarray):
    """Cell index and fraction of ``values`` on a uniform grid (clamped to its ends)."""
    step = grid[1] - grid[0]
    x = np.clip((values - grid[0]) / step, 0.0, grid.size - 1.0)
    index = np.minimum(x.astype(int), grid.size - 2)
    return index, x - index


def _bilinear(table: np.ndarray, weights) -> np.ndarray:
    i, fi, j, fj = weights[:4]
    t00, t01 = table[i, j], table[i, j + 1]
    t10, t11 = table[i + 1, j], table[i + 1, j + 1]
    return (t00 * (1 - fj) + t01 * fj) * (1 - fi) + (t10 * (1 - fj) + t11 * fj) * fi


def _inverse_table(curves, slips, peak_positive, peak_negative) -> np.ndarray:
    """Slip against force / peak (``N_USE`` nodes from -1 to 1) at every table node.

    The curve is taken on its stable branch, between its negative and positive peaks;
    ``use = F / peak_positive`` for F >= 0 and ``F / peak_negative`` below.
    """
    uses = np.linspace(-1.0, 1.0, N_USE)
    flat = curves.reshape(-1, slips.size)
    pos, neg = peak_positive.ravel(), peak_negative.ravel()
    out = np.zeros((flat.shape[0], N_USE))
    for row, (curve, p, n) in enumerate(zip(flat, pos, neg, strict=True)):
        if p <= 0.0 or n <= 0.0:
            continue  # an unloaded tyre: no force, zero slip
        low, high = int(np.argmin(curve)), int(np.argmax(curve))
        step = 1 if high >= low else -1
        branch = slice(low, high + step, step)
        force, slip = curve[branch], slips[branch]
        use = np.where(force >= 0.0, force / p, force / n)
        use = np.maximum.accumulate(np.clip(use, -1.0, 1.0))
        keep = np.concatenate([[True], np.diff(use) > 1e-12])
        out[row] = np.interp(uses, use[keep], slip[keep])
    return out.reshape(*curves.shape[:2], N_USE)


def _slip_lookup(table, weights, force, peaks) -> np.ndarray:
    """Trilinear look-up of an inverse table at (load, inclination, force / peak)."""
    force = np.asarray(force, float)
    positive, negative = peaks
    use = np.where(
        force >= 0.0, force / np.maximum(positive, 1e-9), force / np.maximum(negative, 1e-9)
    )
    x = (np.clip(use, -1.0, 1.0) + 1.0) * 0.5 * (N_USE - 1)
    k = np.minimum(x.astype(int), N_USE - 2)
    fk = x - k
    i, fi, j, fj = weights[:4]
    out = 0.0
    for ii, jj, w in (
        (i, j, (1 - fi) * (1 - fj)),
        (i, j + 1, (1 - fi) * fj),
        (i + 1, j, fi * (1 - fj)),
        (i + 1, j + 1, fi * fj),
    ):
        out = out + w * (table[ii, jj, k] * (1 - fk) + table[ii, jj, k + 1] * fk)
    return out
