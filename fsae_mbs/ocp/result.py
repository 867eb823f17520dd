"""The outcome of one minimum-lap-time solve: :class:`OcpResult`, read from IPOPT's answer.

Per-point states, controls and channels by name (SI, names of
:mod:`fsae_mbs.ocp.model`), the elapsed time and the racing line in the track's ground
frame (m). A solve that did not reach IPOPT's optimal status keeps its last iterate, with
``lap_time_s = None``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from fsae_mbs.errors import SimulationError
from fsae_mbs.ocp.model import CHANNEL_NAMES, CONTROL_NAMES, STATE_NAMES
from fsae_mbs.ocp.settings import PARAMETER_KEYS

#: IPOPT's return statuses that count as an optimal lap.
IPOPT_OPTIMAL = ("Solve_Succeeded",)


@dataclass
class OcpResult:
    """The outcome of one solve.

    Attributes
    ----------
    success : bool
        True when IPOPT reports its optimal status.
    solver_status : str
        IPOPT's return status (e.g. ``Solve_Succeeded``, ``Maximum_Iterations_Exceeded``).
    message : str
        One line for a user: the lap time, or what failed and what the iterate is.
    iterations : int
    solve_time_s, build_time_s : float
        Wall time in IPOPT (with function evaluations) and to build the NLP, s.
    lap_time_s : float or None
        The optimal lap time, s; None when the solve failed.
    best_iterate_lap_time_s : float
        Lap time of the returned iterate (meaningful only with ``success``), s.
    constraint_violation : float
        Largest scaled constraint violation of the returned iterate.
    regularisation_s : float
        The control-rate penalty in the cost, s.
    parameters : dict
        The static parameters (:data:`~fsae_mbs.ocp.settings.PARAMETER_KEYS`), SI;
        ``free_parameters`` lists those that were optimised.
    s_m : ndarray
        Arc length of every grid point, m.
    states, controls, channels : dict of ndarray
        Per-point values by name (``STATE_NAMES``, ``CONTROL_NAMES``, ``CHANNEL_NAMES``),
        SI.
    time_s : ndarray
        Elapsed time at each point, s.
    x_m, y_m : ndarray
        The racing line in the track's ground frame, m.
    """

    success: bool
    solver_status: str
    message: str
    iterations: int
    solve_time_s: float
    build_time_s: float
    lap_time_s: float | None
    best_iterate_lap_time_s: float
    constraint_violation: float
    regularisation_s: float
    parameters: dict
    free_parameters: tuple[str, ...]
    s_m: np.ndarray
    states: dict
    controls: dict
    channels: dict
    time_s: np.ndarray
    x_m: np.ndarray
    y_m: np.ndarray
    scheme: str = "trapezoidal"
    solution: dict = field(default_factory=dict, repr=False)

    @property
    def speed_m_per_s(self) -> np.ndarray:
        """Speed over ground at each point, m/s."""
        return self.channels["speed"]

    def summary(self) -> dict:
        """The headline figures as a JSON-ready dict."""
        return {
            "success": self.success,
            "solver_status": self.solver_status,
            "message": self.message,
            "lap_time_s": self.lap_time_s,
            "best_iterate_lap_time_s": self.best_iterate_lap_time_s,
            "solve_time_s": self.solve_time_s,
            "build_time_s": self.build_time_s,
            "iterations": self.iterations,
            "constraint_violation": self.constraint_violation,
            "regularisation_s": self.regularisation_s,
            "scheme": self.scheme,
            "points": int(self.s_m.size),
            "parameters": dict(self.parameters),
            "free_parameters": list(self.free_parameters),
        }


class OcpSolveError(SimulationError):
    """IPOPT did not reach its optimal status; ``partial`` holds the :class:`OcpResult`."""

    def __init__(self, result: OcpResult):
        self.result = result
        super().__init__(result.message, time_s=result.solve_time_s, partial=result)


def read_solution(
    transcription, solution, stats, solve_time_s, build_time_s, lbx, ubx, free
) -> OcpResult:
    """The :class:`OcpResult` of IPOPT's ``solution`` and ``stats``.

    Parameters
    ----------
    transcription : LapTranscription
        The NLP that was solved (:mod:`~fsae_mbs.ocp.transcription`).
    solution, stats : dict
        What the CasADi solver returned, and its ``stats()``.
    solve_time_s, build_time_s : float
        Wall times of the solve and of building the problem, s.
    lbx, ubx : ndarray
        The decision vector's bounds of the solve (for the constraint violation).
    free : tuple of str
        Keys of the parameters that were optimised.
    """
    w = np.array(solution["x"]).ravel()
    g = np.array(solution["g"]).ravel()
    status = str(stats.get("return_status", "unknown"))
    success = bool(stats.get("success", False)) and status in IPOPT_OPTIMAL
    states, controls, params = transcription.unpack(w)
    lap_time, regularisation = (float(v) for v in transcription.lap_parts(w))
    violation = _violation(g, transcription.lbg, transcription.ubg, w, lbx, ubx)
    grid = transcription.grid
    channels = np.array(
        transcription.model.channels.map(grid.n_points)(
            *_point_arguments(transcription, states, controls, params)
        )
    )
    iterations = int(stats.get("iter_count", -1))
    message = (
        f"optimal lap {lap_time:.3f} s after {iterations} IPOPT iterations"
        if success
        else f"IPOPT stopped with status {status} after {iterations} iterations; the "
        f"returned iterate (lap {lap_time:.3f} s, constraint violation {violation:.2e}) "
        "is not an optimal lap"
    )
    x_line, y_line = _racing_line(transcription.track, grid.s_m, states[0])
    return OcpResult(
        success=success,
        solver_status=status,
        message=message,
        iterations=iterations,
        solve_time_s=solve_time_s,
        build_time_s=build_time_s,
        lap_time_s=lap_time if success else None,
        best_iterate_lap_time_s=lap_time,
        constraint_violation=violation,
        regularisation_s=regularisation,
        parameters=dict(zip(PARAMETER_KEYS, (float(v) for v in params), strict=True)),
        free_parameters=free,
        s_m=grid.s_m.copy(),
        states=dict(zip(STATE_NAMES, states, strict=True)),
        controls=dict(zip(CONTROL_NAMES, controls, strict=True)),
        channels=dict(zip(CHANNEL_NAMES, channels, strict=True)),
        time_s=_elapsed_time(transcription, states, controls, params),
        x_m=x_line,
        y_m=y_line,
        scheme=grid.scheme,
        solution={
            "x": w,
            "lam_g": np.array(solution["lam_g"]).ravel(),
            "lam_x": np.array(solution["lam_x"]).ravel(),
        },
    )


def _point_arguments(transcription, states, controls, params):
    """The model's arguments at every grid point (SI): states, controls, parameters and
    the track's curvature."""
    m = transcription.grid.n_points
    return (
        states,
        controls,
        ca.repmat(params, 1, m),
        transcription.track.curvature_at(transcription.grid.s_m).reshape(1, -1),
    )


def _elapsed_time(transcription, states, controls, params) -> np.ndarray:
    """Time at each point from the start (trapezoidal sum of dt/ds), s."""
    m = transcription.grid.n_points
    _, dt_ds, _, _ = transcription.model.node.map(m)(
        *_point_arguments(transcription, states, controls, params)
    )
    rate = np.array(dt_ds).ravel()
    gaps = np.diff(transcription.grid.s_m)
    return np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * gaps)])


def _racing_line(track, s_m, offset) -> tuple[np.ndarray, np.ndarray]:
    """The line at lateral ``offset`` (m, positive left) in the track's ground frame, m."""
    x, y = track.position_at(s_m)
    heading = track.heading_at(s_m)
    return x - offset * np.sin(heading), y + offset * np.cos(heading)


def _violation(g, lbg, ubg, w, lbx, ubx) -> float:
    """Largest violation of the constraint and variable bounds (scaled)."""
    g_violation = np.maximum(lbg - g, 0.0) + np.maximum(g - ubg, 0.0)
    x_violation = np.maximum(lbx - w, 0.0) + np.maximum(w - ubx, 0.0)
    return float(max(np.max(g_violation, initial=0.0), np.max(x_violation, initial=0.0)))
