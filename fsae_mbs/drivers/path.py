"""A driving line on the ground: points with arc length, heading and curvature.

Frame: the ground frame of the run, ISO 8855 (x forward at the start, y left, z up); the
origin is the start point. Curvature is positive for a left turn. SI units.
"""

from __future__ import annotations

import hashlib
import math
from bisect import bisect_left, bisect_right
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path as FilePath

import numpy as np

from fsae_mbs.errors import InputError
from fsae_mbs.io.tables import read_numeric_columns


@dataclass(frozen=True)
class Segment:
    """One piece of a path built from primitives.

    Attributes
    ----------
    length_m : float
        Arc length of the piece, m.
    curvature_per_m : float
        Constant curvature, 1/m: 0 for a straight, +1/R for a left arc, -1/R for a right arc.
    """

    length_m: float
    curvature_per_m: float = 0.0

    @classmethod
    def straight(cls, length_m: float) -> Segment:
        """A straight of ``length_m``."""
        return cls(length_m, 0.0)

    @classmethod
    def arc(cls, radius_m: float, angle_rad: float) -> Segment:
        """An arc of signed ``radius_m`` (positive turns left) through ``angle_rad``."""
        if radius_m == 0.0:
            raise InputError("an arc needs a non-zero radius", key="radius_m")
        return cls(abs(radius_m * angle_rad), 1.0 / radius_m)


@dataclass(frozen=True)
class Projection:
    """Where a point stands relative to a path.

    Attributes
    ----------
    s_m : float
        Arc length of the nearest path point, m.
    lateral_offset_m : float
        Signed distance from the path, positive to the left of it, m.
    heading_rad : float
        Path heading at ``s_m``, rad.
    curvature_per_m : float
        Path curvature at ``s_m``, 1/m.
    """

    s_m: float
    lateral_offset_m: float
    heading_rad: float
    curvature_per_m: float


class Path:
    """A planar driving line through points, with arc length, heading and curvature.

    Parameters
    ----------
    x_m, y_m : array_like
        Points in driving order, m.
    curvature_per_m : array_like, optional
        Curvature at each point, 1/m; estimated from the points when omitted.
    name : str
    s_m : array_like, optional
        Exact arc length at each point, m (default: the sum of the chords).
    """

    def __init__(self, x_m, y_m, curvature_per_m=None, name: str = "path", s_m=None):
        x, y = np.asarray(x_m, dtype=float), np.asarray(y_m, dtype=float)
        if x.ndim != 1 or x.shape != y.shape or x.size < 2:
            raise InputError("a path needs two or more (x, y) points", key=name)
        step = np.hypot(np.diff(x), np.diff(y))
        if np.any(step <= 0.0) or not np.all(np.isfinite(step)):
            raise InputError("path points must be distinct and finite", key=name)
        self.name = name
        self.x_m, self.y_m = x, y
        self.s_m = np.concatenate([[0.0], np.cumsum(step)]) if s_m is None else np.asarray(s_m)
        self._segment_heading = np.arctan2(np.diff(y), np.diff(x))
        self.heading_rad = np.unwrap(np.append(self._segment_heading, self._segment_heading[-1]))
        if curvature_per_m is None:
            curvature_per_m = _estimated_curvature(self.s_m, self.heading_rad)
        self.curvature_per_m = np.asarray(curvature_per_m, dtype=float)
        self._lists = _PathLists(self)

    def __getstate__(self) -> dict:
        """Pickle the arrays only (the lists are rebuilt on loading)."""
        return {key: value for key, value in self.__dict__.items() if key != "_lists"}

    def __setstate__(self, state: dict) -> None:
        """Restore the arrays and rebuild the lists."""
        self.__dict__.update(state)
        self._lists = _PathLists(self)

    def __eq__(self, other) -> bool:
        """Equal paths: the same name and the same points, arc lengths and curvatures."""
        if not isinstance(other, Path):
            return NotImplemented
        return self.name == other.name and all(
            np.array_equal(getattr(self, key), getattr(other, key))
            for key in ("x_m", "y_m", "s_m", "curvature_per_m")
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        """Name, size and a digest of the points: the same text for equal paths (so that
        :func:`fsae_mbs.result.data_hash` of an event holding one is reproducible)."""
        digest = hashlib.sha256()
        for key in ("x_m", "y_m", "s_m", "curvature_per_m"):
            digest.update(np.ascontiguousarray(getattr(self, key), dtype=float).tobytes())
        return (
            f"Path({self.name!r}, {self.s_m.size} points, {self.length_m:.6g} m, "
            f"sha256 {digest.hexdigest()[:16]})"
        )

    @property
    def length_m(self) -> float:
        """Total arc length, m."""
        return float(self.s_m[-1])

    @classmethod
    def from_segments(
        cls,
        segments: Sequence[Segment],
        start_xy_m: tuple[float, float] = (0.0, 0.0),
        start_heading_rad: float = 0.0,
        spacing_m: float = 0.05,
        name: str = "path",
    ) -> Path:
        """Build a path of straights and arcs, sampled every ``spacing_m`` or closer."""
        xs, ys, ks = [start_xy_m[0]], [start_xy_m[1]], [segments[0].curvature_per_m]
        x, y, heading = float(start_xy_m[0]), float(start_xy_m[1]), float(start_heading_rad)
        ss = [0.0]
        for segment in segments:
            count = max(1, math.ceil(segment.length_m / spacing_m))
            ds, k = segment.length_m / count, segment.curvature_per_m
            for _ in range(count):
                x, y, heading = _advance(x, y, heading, ds, k)
                xs.append(x)
                ys.append(y)
                ks.append(k)
                ss.append(ss[-1] + ds)
        return cls(xs, ys, ks, name=name, s_m=ss)

    @classmethod
    def from_csv(cls, file: str | FilePath, name: str | None = None) -> Path:
        """Read a path from a CSV file with columns ``x_m,y_m`` (header row required)."""
        columns = read_numeric_columns(FilePath(file), ("x_m", "y_m"))
        return cls(columns["x_m"], columns["y_m"], name=name or FilePath(file).stem)

    def point_at(self, s_m: float) -> tuple[float, float]:
        """Path point at arc length ``s_m`` (clamped to the path; linear beyond its end)."""
        if s_m > self.length_m:
            heading = self.heading_rad[-1]
            extra = s_m - self.length_m
            return (
                float(self.x_m[-1] + extra * math.cos(heading)),
                float(self.y_m[-1] + extra * math.sin(heading)),
            )
        return float(np.interp(s_m, self.s_m, self.x_m)), float(np.interp(s_m, self.s_m, self.y_m))

    def curvature_at(self, s_m: float) -> float:
        """Curvature at ``s_m``, 1/m (0 beyond the end)."""
        lists = self._lists
        if s_m > lists.length_m:
            return 0.0
        index = min(max(bisect_right(lists.s, s_m), 1), len(lists.s) - 1)
        return lists.curvature[index]

    def heading_at(self, s_m: float) -> float:
        """Heading at ``s_m``, rad (continuous along the path)."""
        return float(np.interp(s_m, self.s_m, self.heading_rad))

    def project(
        self, x_m: float, y_m: float, s_hint_m: float | None = None, window_m: float = 10.0
    ) -> Projection:
        """Nearest point of the path to ``(x_m, y_m)``.

        Parameters
        ----------
        s_hint_m : float, optional
            Where the point was last; the search then looks only within ``window_m`` of it,
            so that a path crossing itself (a figure of eight) is followed in order.
        """
        last = len(self._lists.s) - 1
        if s_hint_m is None or not math.isfinite(x_m + y_m + s_hint_m - window_m):
            # the whole path (or a NaN or infinite input): numpy's search
            lo, hi = 0, last
            if s_hint_m is not None:
                lo = min(max(int(np.searchsorted(self.s_m, s_hint_m - window_m)) - 1, 0), last - 1)
                hi = max(min(int(np.searchsorted(self.s_m, s_hint_m + window_m)) + 1, last), lo + 1)
            nearest = self._nearest_numpy(x_m, y_m, lo, hi)
        else:  # the same window and answer in plain Python: cheaper than numpy's calls
            s = self._lists.s
            lo = min(max(bisect_left(s, s_hint_m - window_m) - 1, 0), last - 1)
            hi = max(min(bisect_left(s, s_hint_m + window_m) + 1, last), lo + 1)
            start = min(max(bisect_right(s, s_hint_m) - 1, lo), hi - 1)
            nearest = self._lists.nearest(x_m, y_m, lo, hi, start)
        return self._projection(x_m, y_m, *nearest)

    def _nearest_numpy(self, x_m: float, y_m: float, lo: int, hi: int):
        """Nearest of segments ``lo`` ... ``hi - 1`` (see :meth:`_PathLists.nearest`)."""
        x0, y0 = self.x_m[lo:hi], self.y_m[lo:hi]
        dx, dy = self.x_m[lo + 1 : hi + 1] - x0, self.y_m[lo + 1 : hi + 1] - y0
        length2 = dx * dx + dy * dy
        fraction = np.clip(((x_m - x0) * dx + (y_m - y0) * dy) / length2, 0.0, 1.0)
        px, py = x0 + fraction * dx, y0 + fraction * dy
        best = int(np.argmin((x_m - px) ** 2 + (y_m - py) ** 2))
        return lo + best, float(fraction[best]), float(px[best]), float(py[best])

    def _projection(
        self, x_m: float, y_m: float, index: int, fraction: float, px: float, py: float
    ) -> Projection:
        """The projection on the point ``(px, py)``, ``fraction`` along segment ``index``."""
        lists = self._lists
        s = lists.s[index] + fraction * (lists.s[index + 1] - lists.s[index])
        heading = lists.segment_heading[index]
        cross = math.cos(heading) * (y_m - py) - math.sin(heading) * (x_m - px)
        if index == len(lists.s) - 2 and fraction >= 1.0:
            # beyond the end: measure along the extended last segment
            along = (x_m - lists.x[-1]) * math.cos(heading) + (y_m - lists.y[-1]) * math.sin(
                heading
            )
            s = lists.length_m + max(along, 0.0)
        return Projection(s, cross, self.heading_at(s), self.curvature_at(s))


class _PathLists:
    """A path's arrays as plain Python lists: cheap to index one point at a time.

    Parameters
    ----------
    path : Path
    """

    def __init__(self, path: Path):
        x, y = path.x_m, path.y_m
        self.x, self.y, self.s = x.tolist(), y.tolist(), path.s_m.tolist()
        self.length_m = path.length_m
        self.curvature = path.curvature_per_m.tolist()
        self.segment_heading = path._segment_heading.tolist()
        dx, dy = x[1:] - x[:-1], y[1:] - y[:-1]
        self.dx, self.dy, self.length2 = dx.tolist(), dy.tolist(), (dx * dx + dy * dy).tolist()
        chord = np.concatenate([[0.0], np.cumsum(np.hypot(dx, dy))])
        #: Distance along the chords from the start, m (for bounds: a point of segments
        #: i ... k - 1 is within chord[k] - chord[i] of point i and of point k).
        self.chord = chord.tolist()
        #: Margin of the bounds, m: far above their rounding errors, far below the spacing.
        self.slack_m = 1e-6 * (1.0 + float(np.max(np.abs(x)) + np.max(np.abs(y)) + chord[-1]))

    def segment(self, k: int, x_m: float, y_m: float) -> tuple[float, float, float, float]:
        """Squared distance of ``(x_m, y_m)`` to segment ``k``, m^2, with the fraction along
        it and the nearest point (as :meth:`Path._nearest_numpy`, operation for operation)."""
        x0, y0, dx, dy = self.x[k], self.y[k], self.dx[k], self.dy[k]
        fraction = ((x_m - x0) * dx + (y_m - y0) * dy) / self.length2[k]
        fraction = 0.0 if fraction < 0.0 else 1.0 if fraction > 1.0 else fraction  # np.clip
        px, py = x0 + fraction * dx, y0 + fraction * dy
        ex, ey = x_m - px, y_m - py
        return ex * ex + ey * ey, fraction, px, py

    def nearest(self, x_m: float, y_m: float, lo: int, hi: int, start: int):
        """Nearest of segments ``lo`` ... ``hi - 1`` to the finite point ``(x_m, y_m)``: its
        index, the fraction along it and the nearest point (the first one on a tie).

        The answer of a search of every segment, but skipping the segments a bound rules
        out: a point ``d`` from path point ``i`` is at least ``d - (chord[k] - chord[i])``
        from the path between points ``i`` and ``k``. From segment ``start`` (near the
        answer), the walks come in from the ends of the window: far from the point, the
        bound skips most of the way at once.
        """
        best = (*self.segment(start, x_m, y_m), start)
        best = self._walk_down(x_m, y_m, best, hi - 1, start + 1)
        _, fraction, px, py, index = self._walk_up(x_m, y_m, best, lo, start)
        return index, fraction, px, py

    def _walk_up(self, x_m: float, y_m: float, best: tuple, k: int, stop: int) -> tuple:
        """``best`` (squared distance, fraction, point, index) of it and segments ``k``,
        ``k + 1`` ... ``stop - 1``."""
        x, y, chord = self.x, self.y, self.chord
        radius = math.sqrt(best[0]) + self.slack_m
        while k < stop:
            gap = math.hypot(x_m - x[k], y_m - y[k]) - radius  # from segment k's start
            if gap > chord[k + 1] - chord[k]:  # on to the first segment not ruled out
                k = bisect_left(chord, chord[k] + gap, k + 1, stop + 1) - 1
                continue
            best, radius = self._better(best, radius, k, x_m, y_m)
            k += 1
        return best

    def _walk_down(self, x_m: float, y_m: float, best: tuple, k: int, stop: int) -> tuple:
        """``best`` (squared distance, fraction, point, index) of it and segments ``k``,
        ``k - 1`` ... ``stop``."""
        x, y, chord = self.x, self.y, self.chord
        radius = math.sqrt(best[0]) + self.slack_m
        while k >= stop:
            gap = math.hypot(x_m - x[k + 1], y_m - y[k + 1]) - radius  # from segment k's end
            if gap > chord[k + 1] - chord[k]:  # back to the first segment not ruled out
                k = bisect_right(chord, chord[k + 1] - gap, stop, k + 1) - 1
                continue
            best, radius = self._better(best, radius, k, x_m, y_m)
            k -= 1
        return best

    def _better(self, best: tuple, radius: float, k: int, x_m: float, y_m: float):
        """``best`` and the radius of its bound, or segment ``k`` if nearer (or as near and
        earlier: numpy's argmin takes the first minimum)."""
        candidate = self.segment(k, x_m, y_m)
        if candidate[0] < best[0] or (candidate[0] == best[0] and k < best[4]):
            return (*candidate, k), math.sqrt(candidate[0]) + self.slack_m
        return best, radius


def _advance(x: float, y: float, heading: float, ds: float, k: float):
    """Exact motion along an arc of curvature ``k`` (or a straight) by ``ds``."""
    if abs(k) < 1e-12:
        return x + ds * math.cos(heading), y + ds * math.sin(heading), heading
    new_heading = heading + k * ds
    x += (math.sin(new_heading) - math.sin(heading)) / k
    y -= (math.cos(new_heading) - math.cos(heading)) / k
    return x, y, new_heading


def _estimated_curvature(s: np.ndarray, heading: np.ndarray) -> np.ndarray:
    """d(heading)/ds by central differences (one-sided at the ends), 1/m."""
    if s.size < 3:
        return np.zeros_like(s)
    return np.gradient(heading, s)
