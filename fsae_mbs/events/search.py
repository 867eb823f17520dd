"""Limit-speed search: the highest entry speed at which a run stays stable.

Bracketing by steps from a first guess; then the limit to a resolution. "Stable" is
whatever the run says (for the skidpad: the event completed without spinning or leaving
the lane). A run may also give its **stability margins**: for each of its stability
criteria, the fraction of the criterion's limit it left unused, a dimensionless measured
quantity, positive when the criterion holds and zero at its limit (none when not
measured, as in a run an abort ended at a limit). The limit is then the lowest zero of a
criterion's margin (:func:`margin_zero`): interpolated between the highest stable run and
the lowest unstable one when that one's margins were measured, else extrapolated beyond
the highest stable runs. The search runs next just below that zero, until it lies within
the resolution above the highest stable run; without a usable margin it bisects the
bracket down to the resolution, and the limit is the highest stable speed. Either way the
limit moves continuously with the car to within the resolution, not in steps of a
bisection tolerance. Speeds in m/s.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

#: How the limit was found (:attr:`SearchOutcome.method`).
MARGIN, BISECTION, HIGHEST_STABLE = "margin", "bisection", "highest stable run"


@dataclass
class SearchRun:
    """One run of the search.

    Attributes
    ----------
    margins : mapping of str to float
        Stability margin of each criterion (``"steering lock"``), dimensionless: > 0 the
        criterion holds, <= 0 not; empty when not measured.
    """

    speed_m_per_s: float
    stable: bool
    reason: str
    result: object = None
    margins: Mapping[str, float] = field(default_factory=dict)

    @property
    def criterion(self) -> str | None:
        """The criterion nearest its limit (None without margins)."""
        return min(self.margins, key=self.margins.get) if self.margins else None

    @property
    def margin(self) -> float | None:
        """The least margin (None without margins)."""
        return self.margins[self.criterion] if self.margins else None


@dataclass
class SearchOutcome:
    """The search's answer.

    Attributes
    ----------
    limit_speed_m_per_s : float, optional
        The limit (None when no stable speed was found).
    lowest_unstable_m_per_s : float, optional
        The lowest unstable speed above the highest stable one (None: none found).
    method : str
        :data:`MARGIN` (zero of ``criterion``'s margin through ``fitted``), :data:`BISECTION`
        (the highest stable speed of a bracket no wider than the resolution) or
        :data:`HIGHEST_STABLE` (not converged: the highest stable speed).
    resolution_m_per_s : float, optional
        How far the limit may lie from what the runs measured: for the margin, the
        distance beyond the highest stable run; else the bracket's width (None without an
        unstable run).
    fitted : tuple of SearchRun
        The runs the margin's zero was taken through, slowest first (empty unless
        ``method`` is the margin).
    criterion : str
        The criterion whose margin gave the limit ("" unless ``method`` is the margin).
    """

    limit_speed_m_per_s: float | None
    lowest_unstable_m_per_s: float | None
    runs: list[SearchRun] = field(default_factory=list)
    reason: str = ""
    method: str = ""
    resolution_m_per_s: float | None = None
    fitted: tuple[SearchRun, ...] = ()
    criterion: str = ""

    @property
    def stable_runs(self) -> list[SearchRun]:
        """The stable runs, fastest first."""
        return sorted((r for r in self.runs if r.stable), key=lambda r: -r.speed_m_per_s)

    @property
    def best(self) -> SearchRun | None:
        """The highest stable run (its speed the limit, or the nearest below it)."""
        stable = self.stable_runs
        return stable[0] if stable else None


def limit_speed_search(
    run_at: Callable[[float], SearchRun],
    start_m_per_s: float,
    step_m_per_s: float,
    tolerance_m_per_s: float,
    max_runs: int = 12,
    min_speed_m_per_s: float = 1.0,
    on_run: Callable[[SearchRun], None] | None = None,
) -> SearchOutcome:
    """Find the limit speed to within ``tolerance_m_per_s`` (the resolution).

    Parameters
    ----------
    run_at : callable
        ``run_at(speed) -> SearchRun``.
    start_m_per_s, step_m_per_s : float
        First guess and bracketing step.
    tolerance_m_per_s : float
        Resolution: stop when the margin's zero lies this close above the highest stable
        run, or the stable and unstable bounds are this close.
    max_runs : int
        Largest number of runs.
    min_speed_m_per_s : float
        Below this the search gives up: no stable speed.
    on_run : callable, optional
        Called after every run (progress display).
    """
    runs: list[SearchRun] = []

    def run(speed: float) -> SearchRun:
        result = run_at(speed)
        runs.append(result)
        if on_run is not None:
            on_run(result)
        return result

    stable, unstable = None, None
    speed = start_m_per_s
    while len(runs) < max_runs and (stable is None or unstable is None):
        if run(speed).stable:
            stable = speed
            speed = speed + step_m_per_s if unstable is None else speed
        else:
            unstable = speed
            speed = speed - step_m_per_s
            if stable is None and speed < min_speed_m_per_s:
                return SearchOutcome(None, unstable, runs, "no stable speed above the minimum")
    if stable is None:
        return SearchOutcome(None, unstable, runs, f"no stable speed in {len(runs)} runs")
    if unstable is None:
        why = f"still stable at {stable:.2f} m/s after {len(runs)} runs (no upper bound)"
        return SearchOutcome(stable, None, runs, why, HIGHEST_STABLE)
    while True:
        found = margin_zero(runs, stable, unstable)
        zero = None if found is None else found[0]
        if zero is not None and zero - stable <= tolerance_m_per_s:
            why = "converged on the stability margin"
            return SearchOutcome(zero, unstable, runs, why, MARGIN, zero - stable, *found[1:])
        if unstable - stable <= tolerance_m_per_s + 1e-12:
            return SearchOutcome(stable, unstable, runs, "converged", BISECTION, unstable - stable)
        if len(runs) >= max_runs:
            why = f"stopped after {len(runs)} runs, not converged"
            return SearchOutcome(stable, unstable, runs, why, HIGHEST_STABLE, unstable - stable)
        # just below the zero (a stable run there ends the search), else bisect
        speed = 0.5 * (stable + unstable) if zero is None else zero - 0.5 * tolerance_m_per_s
        if run(speed).stable:
            stable = speed
        else:
            unstable = speed


def margin_zero(runs: list[SearchRun], stable: float, unstable: float):
    """``(zero, runs, criterion)``: the lowest speed inside ``[stable, unstable)`` where a
    criterion's margin crosses zero, the runs it was taken through and the criterion; None
    without two measured margins of a criterion, or when no zero falls inside (the margins
    are not what limits these runs).

    When the lowest unstable run's margins were measured, each criterion it fails is
    interpolated linearly between it and the highest stable run. Otherwise each criterion
    is extrapolated beyond the highest stable runs: a parabola through the three highest
    (a margin that falls ever faster towards the limit, as the steering does while the
    tyres saturate), else a straight line through two."""
    by_speed = {run.speed_m_per_s: run for run in runs}
    top, low = by_speed[stable], by_speed[unstable]
    below = sorted(
        (r for r in runs if r.stable and r.speed_m_per_s <= stable and r.margins),
        key=lambda r: -r.speed_m_per_s,
    )
    found = []
    for criterion in top.margins:
        if low.margins:
            if low.margins.get(criterion, 1.0) <= 0.0:
                found.append(_line_zero((top, low), criterion, stable, unstable))
            continue
        history = [r for r in below if criterion in r.margins][:3]  # fastest first
        zero = None
        if len(history) == 3:
            zero = _parabola_zero(history[::-1], criterion, stable, unstable)
        if zero is None and len(history) >= 2:
            zero = _line_zero(history[1::-1], criterion, stable, unstable)
        found.append(zero)
    found = [zero for zero in found if zero is not None]
    return min(found, key=lambda zero: zero[0]) if found else None


def _line_zero(pair: list[SearchRun], criterion: str, stable: float, unstable: float):
    """Zero of the straight line through two runs' margins (falling with speed)."""
    (v_a, m_a), (v_b, m_b) = ((r.speed_m_per_s, r.margins[criterion]) for r in pair)
    if not m_a > m_b:  # the margin must fall with speed
        return None
    zero = v_a + m_a * (v_b - v_a) / (m_a - m_b)
    return (zero, tuple(pair), criterion) if stable <= zero < unstable else None


def _parabola_zero(three: list[SearchRun], criterion: str, stable: float, unstable: float):
    """Lowest zero above ``stable`` of the parabola through three runs' margins, where it
    falls with speed; None when it has none inside the bracket."""
    speeds = np.array([r.speed_m_per_s for r in three]) - stable
    curve = np.polyfit(speeds, [r.margins[criterion] for r in three], 2)
    roots = [z.real + stable for z in np.roots(curve) if abs(z.imag) < 1e-12]
    falling = [z for z in roots if np.polyval(np.polyder(curve), z - stable) < 0.0]
    inside = sorted(z for z in falling if stable <= z < unstable)
    return (float(inside[0]), tuple(three), criterion) if inside else None


def at_limit(outcome: SearchOutcome, figures_of: Callable[[SearchRun], Mapping]):
    """The figures at the limit and how they were taken: ``(figures, (speed, speed))``.

    Linear in speed through the two highest stable runs (extrapolated beyond the higher
    by at most the resolution) when the limit lies above the highest stable run;
    otherwise the figures of that run. ``figures_of(run)`` gives a run's figures (numbers,
    None or mappings of them); a figure None in either run is None. The speeds are those
    of the runs used (one when a single run's figures are given).
    """
    stable = outcome.stable_runs
    if not stable:
        return None, ()
    top = stable[0]
    above = outcome.limit_speed_m_per_s - top.speed_m_per_s
    if len(stable) < 2 or above <= 0.0:
        return dict(figures_of(top)), (top.speed_m_per_s,)
    low = stable[1]
    share = 1.0 + above / (top.speed_m_per_s - low.speed_m_per_s)
    return _blend(figures_of(low), figures_of(top), share), (low.speed_m_per_s, top.speed_m_per_s)


def _blend(first, second, share: float):
    """``first + share * (second - first)`` through mappings; None where either is None;
    values that are not numbers (text, flags) from ``second``."""
    if isinstance(first, Mapping) and isinstance(second, Mapping):
        return {key: _blend(first.get(key), value, share) for key, value in second.items()}
    if first is None or second is None:
        return None
    if isinstance(second, bool) or not isinstance(second, int | float):
        return second
    return float(first + share * (second - first))
