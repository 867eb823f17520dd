"""Tracks: a centreline with arc length, heading, signed curvature and widths.

Frame: a fixed ground frame (x, y in the road plane, z up); heading from the x axis,
positive anticlockwise; curvature positive in a left turn (ISO 8855: y left). Widths are
measured from the centreline to the track edges, right and left, m.

A centreline file is checked (enough points, no NaN, no duplicate point, no gap closing a
closed loop, no crossing),
fitted with penalised cubic smoothing splines x(u), y(u) (scipy's
``make_smoothing_spline``, a fixed smoothing length, periodic padding for a closed loop)
and resampled at a uniform arc-length step, so that curvature comes from the spline's
derivatives rather than from differences of noisy points. A distance/curvature table is
integrated for heading and position instead.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy import interpolate
from scipy.spatial import cKDTree

from fsae_mbs.errors import InputError
from fsae_mbs.io.track_csv import TrackTable, read_track_table

MIN_POINTS = 5  #: fewest centreline points a file may give
DUPLICATE_TOLERANCE_M = 1e-3  #: points closer than this count as the same point
#: A closed loop's step from its last point back to its first longer than this many times
#: its longest other step is a gap (an open track read as closed), not part of the loop.
CLOSING_GAP_FACTOR = 5.0
DEFAULT_STEP_M = 0.5  #: arc-length step of a loaded track, m
DEFAULT_SMOOTHING_M = 1.0  #: length over which the centreline fit smooths, m
DEFAULT_WIDTH_M = 1.5  #: half-width used where a curvature table gives none, m
FINE_STEP_M = 0.02  #: integration step of a curvature table, m


@dataclass(frozen=True, eq=False)
class Track:
    """A track centreline sampled along its arc length.

    For a closed loop the last point is not repeated: the loop closes from the last point
    back to the first over ``length_m - s_m[-1]``. For an open track ``s_m[-1]`` is its
    length.

    Attributes
    ----------
    name : str
    s_m : ndarray, shape (n,)
        Arc length of each point from the start, m (``s_m[0] = 0``, increasing).
    x_m, y_m : ndarray, shape (n,)
        Position in the ground frame, m.
    heading_rad : ndarray, shape (n,)
        Direction of travel from the x axis, rad, unwrapped (continuous).
    curvature_1_per_m : ndarray, shape (n,)
        Signed curvature d(heading)/ds, 1/m (positive: left turn).
    width_left_m, width_right_m : ndarray, shape (n,)
        Distance from the centreline to the left and right edges, m.
    closed : bool
        True for a lap (closed loop), False for an open track (acceleration, sprint).
    length_m : float
        Lap length (closed) or track length (open), m.
    sectors_m : tuple of float
        Sector boundaries inside the track, m; empty means three equal sectors.
    source : Path or None
        The file the track came from.
    """

    name: str
    s_m: np.ndarray
    x_m: np.ndarray
    y_m: np.ndarray
    heading_rad: np.ndarray
    curvature_1_per_m: np.ndarray
    width_left_m: np.ndarray
    width_right_m: np.ndarray
    closed: bool
    length_m: float
    sectors_m: tuple[float, ...] = ()
    source: Path | None = None

    def __post_init__(self):
        for name in ("s_m", "x_m", "y_m", "heading_rad", "curvature_1_per_m"):
            _freeze(self, name)
        _freeze(self, "width_left_m")
        _freeze(self, "width_right_m")

    # -- sizes and steps ------------------------------------------------------------
    @property
    def n_points(self) -> int:
        """Number of points."""
        return int(self.s_m.size)

    @property
    def segment_lengths_m(self) -> np.ndarray:
        """Arc length from each point to the next, m: n values (closed), n - 1 (open)."""
        ends = np.append(self.s_m, self.length_m) if self.closed else self.s_m
        return np.diff(ends)

    @property
    def step_m(self) -> float:
        """Mean distance between points, m."""
        return float(np.mean(self.segment_lengths_m))

    @property
    def sector_edges_m(self) -> np.ndarray:
        """Sector boundaries from 0 to the length, m (three equal sectors by default)."""
        inner = [s for s in self.sectors_m if 0.0 < s < self.length_m]
        if not self.sectors_m:
            inner = [self.length_m / 3.0, 2.0 * self.length_m / 3.0]
        return np.array([0.0, *inner, self.length_m])

    @property
    def total_turning_rad(self) -> float:
        """Heading change over the track, rad (+-2 pi for a simple closed loop)."""
        if not self.closed:
            return float(self.heading_rad[-1] - self.heading_rad[0])
        return float(self._heading_at_end() - self.heading_rad[0])

    # -- look-ups -------------------------------------------------------------------
    def interpolate(self, s_m, values: np.ndarray) -> np.ndarray:
        """Linear interpolation of per-point ``values`` at arc lengths ``s_m``.

        On a closed loop ``s_m`` wraps around the lap (any real number is allowed).
        """
        s = np.asarray(s_m, dtype=float)
        if not self.closed:
            return np.interp(s, self.s_m, values)
        return np.interp(s % self.length_m, *self._periodic(values))

    def curvature_at(self, s_m) -> np.ndarray:
        """Signed curvature at arc lengths ``s_m``, 1/m."""
        return self.interpolate(s_m, self.curvature_1_per_m)

    def position_at(self, s_m) -> tuple[np.ndarray, np.ndarray]:
        """Centreline position ``(x, y)`` at arc lengths ``s_m``, m."""
        return self.interpolate(s_m, self.x_m), self.interpolate(s_m, self.y_m)

    def heading_at(self, s_m) -> np.ndarray:
        """Heading at arc lengths ``s_m``, rad (continuous; on a loop, within one lap)."""
        s = np.asarray(s_m, dtype=float)
        if not self.closed:
            return np.interp(s, self.s_m, self.heading_rad)
        s_ext = np.append(self.s_m, self.length_m)
        return np.interp(
            s % self.length_m, s_ext, np.append(self.heading_rad, self._heading_at_end())
        )

    # -- new tracks from this one -----------------------------------------------------
    def resample(self, step_m: float) -> Track:
        """The same track at a uniform arc-length step close to ``step_m``, m.

        Values are interpolated linearly between the current points; the step is adjusted
        so that a whole number of steps fits the length.
        """
        if not step_m > 0.0:
            raise InputError(f"resampling step must be positive, got {step_m}", key="step_m")
        count = max(int(round(self.length_m / step_m)), 2)
        s = np.linspace(
            0.0, self.length_m, count + (0 if self.closed else 1), endpoint=not self.closed
        )
        if self.closed:
            values = {
                name: self.interpolate(s, getattr(self, name))
                for name in ("x_m", "y_m", "curvature_1_per_m", "width_left_m", "width_right_m")
            }
            values["heading_rad"] = self.heading_at(s)
        else:
            values = {
                name: np.interp(s, self.s_m, getattr(self, name))
                for name in ("x_m", "y_m", "heading_rad", "curvature_1_per_m")
                + ("width_left_m", "width_right_m")
            }
        return dataclasses.replace(self, s_m=s, **values)

    def mirrored(self) -> Track:
        """The mirror image about the x axis: left turns become right turns."""
        return dataclasses.replace(
            self,
            name=f"{self.name} (mirrored)",
            y_m=-self.y_m,
            heading_rad=-self.heading_rad,
            curvature_1_per_m=-self.curvature_1_per_m,
            width_left_m=self.width_right_m,
            width_right_m=self.width_left_m,
        )

    # -- constructors -----------------------------------------------------------------
    @classmethod
    def from_centreline(
        cls,
        x_m,
        y_m,
        width_right_m,
        width_left_m,
        closed: bool = True,
        step_m: float | None = DEFAULT_STEP_M,
        smoothing_m: float = DEFAULT_SMOOTHING_M,
        name: str = "track",
        sectors_m: tuple[float, ...] = (),
        source: Path | None = None,
        rows: np.ndarray | None = None,
    ) -> Track:
        """A track from centreline points: checked, spline-fitted and resampled.

        Parameters
        ----------
        x_m, y_m : array_like
            Centreline points in order of travel, m (a closed loop does not repeat the
            first point at the end).
        width_right_m, width_left_m : array_like
            Distances to the track edges, m.
        closed : bool
            True for a closed loop.
        step_m : float or None
            Arc-length step of the result, m; None keeps about the points' mean spacing.
        smoothing_m : float
            Smoothing length of the centreline fit, m: detail shorter than about this is
            smoothed away (0: the spline passes through every point). The penalty weight
            of ``scipy.interpolate.make_smoothing_spline`` is ``smoothing_m^4 / spacing``,
            which makes its equivalent kernel about ``smoothing_m`` wide.
        rows : array of int, optional
            Line numbers of the points in their file, for error messages.

        Raises
        ------
        InputError
            Too few points, a duplicate point, or a centreline that crosses itself,
            naming the row.
        """
        points = np.column_stack([np.asarray(x_m, float), np.asarray(y_m, float)])
        rows = np.arange(1, len(points) + 1) if rows is None else np.asarray(rows)
        where = _RowNamer(source, rows)
        check_centreline(points, closed, where)
        widths = np.column_stack(
            [np.asarray(width_right_m, float), np.asarray(width_left_m, float)]
        )
        return _fit_spline(points, widths, closed, step_m, smoothing_m, name, sectors_m, source)

    @classmethod
    def from_curvature(
        cls,
        s_m,
        curvature_1_per_m,
        width_right_m=None,
        width_left_m=None,
        closed: bool = False,
        step_m: float | None = DEFAULT_STEP_M,
        name: str = "track",
        sectors_m: tuple[float, ...] = (),
        source: Path | None = None,
        rows: np.ndarray | None = None,
        heading0_rad: float = 0.0,
    ) -> Track:
        """A track from a distance/curvature table; position from integrating heading.

        Parameters
        ----------
        s_m : array_like
            Increasing arc lengths, m. For a closed loop the last value is the lap length
            and that row closes the loop onto the first.
        curvature_1_per_m : array_like
            Signed curvature at each ``s_m``, 1/m (linear in between).
        width_right_m, width_left_m : array_like, optional
            Track half-widths, m (default 1.5 m each side).
        step_m : float or None
            Uniform resampling step, m; None keeps the table's own points.
        heading0_rad : float
            Heading at the start, rad.
        """
        s = np.asarray(s_m, dtype=float)
        kappa = np.asarray(curvature_1_per_m, dtype=float)
        rows = np.arange(1, s.size + 1) if rows is None else np.asarray(rows)
        where = _RowNamer(source, rows)
        width_r = _default_width(width_right_m, s)
        width_l = _default_width(width_left_m, s)
        _check_curvature_table(s, kappa, closed, where)
        s = s - s[0]
        length = float(s[-1])
        s_out = s
        if step_m is not None:
            s_out = np.linspace(0.0, length, max(int(round(length / step_m)), 2) + 1)
        # integrate on the table's rows, the output points and a fine grid (exact heading
        # for the piecewise-linear curvature), then pick the output points
        grid = np.linspace(0.0, length, int(np.ceil(length / FINE_STEP_M)) + 1)
        fine = np.union1d(np.union1d(s, s_out), grid)
        kappa_fine = np.interp(fine, s, kappa)
        heading_fine = heading0_rad + _cumulative_trapezoid(kappa_fine, fine)
        x_fine = _cumulative_trapezoid(np.cos(heading_fine), fine)
        y_fine = _cumulative_trapezoid(np.sin(heading_fine), fine)
        kappa, width_r, width_l = (np.interp(s_out, s, v) for v in (kappa, width_r, width_l))
        s = s_out
        heading, x, y = (np.interp(s, fine, v) for v in (heading_fine, x_fine, y_fine))
        keep = slice(0, -1) if closed else slice(None)
        return cls(
            name,
            s[keep],
            x[keep],
            y[keep],
            heading[keep],
            kappa[keep],
            width_l[keep],
            width_r[keep],
            closed,
            length,
            tuple(sectors_m),
            source,
        )

    @classmethod
    def straight(cls, length_m: float, step_m: float = DEFAULT_STEP_M, half_width_m: float = 1.5):
        """An open straight along x from the origin."""
        s = np.array([0.0, float(length_m)])
        width = [half_width_m] * 2
        name = f"straight {length_m:g} m"
        return cls.from_curvature(s, np.zeros(2), width, width, False, step_m, name=name)

    @classmethod
    def circle(
        cls,
        radius_m: float,
        step_m: float = DEFAULT_STEP_M,
        left: bool = True,
        half_width_m: float = 1.5,
    ) -> Track:
        """A closed circle of centreline radius ``radius_m``, turning left or right."""
        length = 2.0 * np.pi * radius_m
        kappa = (1.0 if left else -1.0) / radius_m
        s = np.array([0.0, length])
        width = [half_width_m] * 2
        name = f"circle R {radius_m:g} m"
        return cls.from_curvature(s, [kappa, kappa], width, width, True, step_m, name=name)

    # -- internals --------------------------------------------------------------------
    def _heading_at_end(self) -> float:
        """Heading on returning to the first point of a loop (continuous with the last)."""
        last = self.heading_rad[-1]
        wrapped = np.angle(np.exp(1j * (self.heading_rad[0] - last)))
        step = self.length_m - self.s_m[-1]
        # the closing step turns by about curvature x length; pick the matching 2 pi branch
        expected = 0.5 * (self.curvature_1_per_m[-1] + self.curvature_1_per_m[0]) * step
        turns = np.round((expected - wrapped) / (2.0 * np.pi))
        return float(last + wrapped + 2.0 * np.pi * turns)

    def _periodic(self, values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return np.append(self.s_m, self.length_m), np.append(values, values[0])


def load_track(
    path: str | Path,
    step_m: float | None = DEFAULT_STEP_M,
    smoothing_m: float = DEFAULT_SMOOTHING_M,
) -> Track:
    """Read a track file (centreline or distance/curvature CSV, see :mod:`fsae_mbs.io.track_csv`).

    Parameters
    ----------
    path : path-like
        The CSV file.
    step_m : float or None
        Arc-length step of the returned track, m; None keeps about the file's spacing.
    smoothing_m : float
        Smoothing length of the centreline fit, m (see :meth:`Track.from_centreline`).

    Raises
    ------
    InputError
        Naming the file and row, for too few points, a NaN or non-number, a duplicate
        point, a self-crossing centreline or non-increasing distances.
    """
    table = read_track_table(path)
    if table.layout == "centreline":
        return _track_from_centreline_table(table, step_m, smoothing_m)
    c = table.columns
    return Track.from_curvature(
        c["s_m"],
        c["curvature_1_per_m"],
        c.get("w_tr_right_m"),
        c.get("w_tr_left_m"),
        closed=table.closed,
        step_m=step_m,
        name=table.name,
        sectors_m=table.sectors_m,
        source=table.path,
        rows=table.rows,
    )


def _track_from_centreline_table(table: TrackTable, step_m, smoothing_m) -> Track:
    c = table.columns
    return Track.from_centreline(
        c["x_m"],
        c["y_m"],
        c["w_tr_right_m"],
        c["w_tr_left_m"],
        closed=table.closed,
        step_m=step_m,
        smoothing_m=smoothing_m,
        name=table.name,
        sectors_m=table.sectors_m,
        source=table.path,
        rows=table.rows,
    )


# -- checks ---------------------------------------------------------------------------
class _RowNamer:
    """Raises InputErrors that name the file and the row of a point."""

    def __init__(self, source: Path | None, rows: np.ndarray):
        self.source, self.rows = source, rows

    def row(self, index: int) -> str:
        return f"row {int(self.rows[index])}"

    def fail(self, index: int, problem: str):
        raise InputError(problem, file=self.source, key=self.row(index))


def check_centreline(points: np.ndarray, closed: bool, where: _RowNamer) -> None:
    """Refuse too few points, NaN, duplicate points and self-crossings (naming rows)."""
    if len(points) < MIN_POINTS:
        where.fail(
            len(points) - 1,
            f"only {len(points)} centreline points; at least {MIN_POINTS} are needed",
        )
    bad = np.flatnonzero(~np.isfinite(points).all(axis=1))
    if bad.size:
        where.fail(bad[0], "coordinate is not a finite number")
    _check_duplicates(points, closed, where)
    if closed:
        _check_closing_gap(points, where)
    _check_crossings(points, closed, where)


def _check_closing_gap(points: np.ndarray, where: _RowNamer) -> None:
    """Refuse a closed loop whose closing step is a gap far longer than every other step."""
    longest = float(np.hypot(*np.diff(points, axis=0).T).max())
    gap = float(np.hypot(*(points[0] - points[-1])))
    if gap > CLOSING_GAP_FACTOR * longest:
        how = "add '# closed = false' to the file" if where.source else "pass closed=False"
        where.fail(
            len(points) - 1,
            f"the loop closes with a gap of {gap:.1f} m from {where.row(len(points) - 1)} back "
            f"to {where.row(0)} ({gap / longest:.0f} times the longest other step, "
            f"{longest:.2f} m): a centreline is a closed loop unless it says otherwise; "
            f"for an open track {how}, for a closed one give the points along the gap",
        )


def _check_duplicates(points: np.ndarray, closed: bool, where: _RowNamer) -> None:
    pairs = cKDTree(points).query_pairs(DUPLICATE_TOLERANCE_M, output_type="ndarray")
    if not len(pairs):
        return
    first, second = min((min(p), max(p)) for p in pairs.tolist())
    if closed and first == 0 and second == len(points) - 1:
        where.fail(
            second,
            "the last point repeats the first: a closed loop must not "
            "repeat its first point (add '# closed = false' for an open track)",
        )
    where.fail(second, f"duplicate point: the same position as {where.row(first)}")


def _check_crossings(points: np.ndarray, closed: bool, where: _RowNamer) -> None:
    starts = points if closed else points[:-1]
    ends = np.roll(points, -1, axis=0) if closed else points[1:]
    count = len(starts)
    lengths = np.hypot(*(ends - starts).T)
    tree = cKDTree(0.5 * (starts + ends))
    pairs = tree.query_pairs(float(lengths.max()) * 1.0001, output_type="ndarray")
    if not len(pairs):
        return
    i, j = np.sort(pairs, axis=1).T
    adjacent = (j - i == 1) | (closed & (i == 0) & (j == count - 1))
    i, j = i[~adjacent], j[~adjacent]
    crossing = _segments_intersect(starts[i], ends[i], starts[j], ends[j])
    if crossing.any():
        order = np.lexsort((i[crossing], j[crossing]))
        a, b = i[crossing][order[0]], j[crossing][order[0]]
        n = len(points)
        where.fail(
            b,
            f"the centreline crosses itself: segment {where.row(b)}-{where.row((b + 1) % n)} "
            f"crosses segment {where.row(a)}-{where.row((a + 1) % n)}",
        )


def _segments_intersect(p1, p2, q1, q2) -> np.ndarray:
    """True where segment p1-p2 meets segment q1-q2 (touching counts), vectorised.

    The orientation tests alone call any two segments of one line crossing (their cross
    products are zero, or rounding's noise about it); their bounding boxes must overlap too.
    """

    def cross(o, a, b):
        return (a[:, 0] - o[:, 0]) * (b[:, 1] - o[:, 1]) - (a[:, 1] - o[:, 1]) * (b[:, 0] - o[:, 0])

    d1, d2 = cross(q1, q2, p1), cross(q1, q2, p2)
    d3, d4 = cross(p1, p2, q1), cross(p1, p2, q2)
    boxes_overlap = np.all(
        (np.maximum(p1, p2) >= np.minimum(q1, q2)) & (np.maximum(q1, q2) >= np.minimum(p1, p2)),
        axis=1,
    )
    return (d1 * d2 <= 0.0) & (d3 * d4 <= 0.0) & boxes_overlap


def _check_curvature_table(s, kappa, closed, where: _RowNamer) -> None:
    if s.size < 2:
        where.fail(max(s.size - 1, 0), f"only {s.size} rows; at least 2 are needed")
    bad = np.flatnonzero(~(np.isfinite(s) & np.isfinite(kappa)))
    if bad.size:
        where.fail(bad[0], "value is not a finite number")
    steps = np.diff(s)
    if (steps <= 0.0).any():
        index = int(np.flatnonzero(steps <= 0.0)[0]) + 1
        where.fail(index, f"s_m = {s[index]} does not increase (previous row {s[index - 1]})")
    if closed and abs(kappa[-1] - kappa[0]) > 1e-6 + 1e-3 * abs(kappa[0]):
        where.fail(
            s.size - 1,
            "the last row of a closed table stands at the lap length and "
            "must repeat the first row's curvature",
        )


# -- spline fit -----------------------------------------------------------------------
def _fit_spline(points, widths, closed, step_m, smoothing_m, name, sectors_m, source) -> Track:
    """Penalised smoothing splines x(u), y(u), resampled at a uniform arc length.

    ``u`` is the chord length along the points. A closed loop is padded with points
    wrapped round from its other end, so the fit is periodic to within the padding's
    influence; only the central lap is kept.
    """
    count = len(points)
    chords = np.hypot(*np.diff(np.vstack([points, points[:1]]), axis=0).T)
    spacing = float(np.mean(chords if closed else chords[:-1]))
    pad = min(count - 1, max(10, int(np.ceil(20.0 * smoothing_m / spacing)))) if closed else 0
    index = np.arange(-pad, count + (pad + 1 if closed else 0))
    padded = points[index % count]
    steps = np.hypot(*np.diff(padded, axis=0).T)
    u = np.concatenate([[0.0], np.cumsum(steps)])
    u0, u1 = u[pad], u[pad + count] if closed else u[-1]
    lam = smoothing_m**4 / spacing if smoothing_m > 0.0 else 0.0
    fx = interpolate.make_smoothing_spline(u, padded[:, 0], lam=lam)
    fy = interpolate.make_smoothing_spline(u, padded[:, 1], lam=lam)
    dfx, dfy = fx.derivative(), fy.derivative()
    u_fine = np.linspace(u0, u1, 20 * count + 1)
    s_fine = _cumulative_trapezoid(np.hypot(dfx(u_fine), dfy(u_fine)), u_fine)
    length = float(s_fine[-1])
    step = spacing if step_m is None else float(step_m)
    n_steps = max(int(round(length / step)), 4)
    s = np.linspace(0.0, length, n_steps + (0 if closed else 1), endpoint=not closed)
    u_s = np.interp(s, s_fine, u_fine)
    dx, dy = dfx(u_s), dfy(u_s)
    ddx, ddy = dfx.derivative()(u_s), dfy.derivative()(u_s)
    curvature = (dx * ddy - dy * ddx) / np.hypot(dx, dy) ** 3
    heading = np.unwrap(np.arctan2(dy, dx))
    u_points = u[pad : pad + count + (1 if closed else 0)]
    width_rows = widths[index[pad : pad + count + (1 if closed else 0)] % count]
    width_r = np.interp(u_s, u_points, width_rows[:, 0])
    width_l = np.interp(u_s, u_points, width_rows[:, 1])
    return Track(
        name,
        s,
        fx(u_s),
        fy(u_s),
        heading,
        curvature,
        width_l,
        width_r,
        closed,
        length,
        tuple(sectors_m),
        source,
    )


def _cumulative_trapezoid(values: np.ndarray, x: np.ndarray) -> np.ndarray:
    increments = 0.5 * (values[1:] + values[:-1]) * np.diff(x)
    return np.concatenate([[0.0], np.cumsum(increments)])


def _default_width(width, s) -> np.ndarray:
    if width is None:
        return np.full(s.shape, DEFAULT_WIDTH_M)
    return np.broadcast_to(np.asarray(width, dtype=float), s.shape).copy()


def _freeze(track: Track, name: str) -> None:
    array = np.array(getattr(track, name), dtype=float)
    array.setflags(write=False)
    object.__setattr__(track, name, array)
