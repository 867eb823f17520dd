"""The highest steady speed of the optimal-control model on a path of constant curvature.

The car holds a constant lateral offset from a centreline of constant curvature with
every state derivative zero, under the same path equalities, inequalities and bounds as
the lap's NLP (:mod:`~fsae_mbs.ocp.transcription`); IPOPT maximises the speed along the
path. On a circular track the optimal-control speed must equal this limit: a check of the
transcription. Frames and units: as :mod:`fsae_mbs.ocp.model` (SI).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import casadi as ca
import numpy as np

from fsae_mbs.ocp.guess import centreline_guess
from fsae_mbs.ocp.model import (
    CONTROL_NAMES,
    CONTROL_SCALE,
    EQUALITY_NAMES,
    INEQUALITY_NAMES,
    PARAMETER_SCALE,
    STATE_NAMES,
    STATE_SCALE,
)
from fsae_mbs.ocp.settings import parameter_values
from fsae_mbs.units import G as G_STANDARD

#: Lateral accelerations (g) of the start points tried, in order, until IPOPT succeeds.
STEADY_STATE_GUESSES_G = (1.5, 0.8, 2.2)
#: Highest start speed tried, m/s.
MAX_GUESS_SPEED_M_PER_S = 25.0


def steady_state_limit(
    transcription,
    aero_map,
    curvature_1_per_m: float,
    offset_m: float = 0.0,
    parameters: Mapping[str, float] | None = None,
) -> dict:
    """Highest steady speed of the transcription's model on a constant-curvature path.

    Parameters
    ----------
    transcription : LapTranscription
        Its model at one point, its car and its variable bounds are used.
    aero_map : AeroMap
        The car's aero map (for the start points).
    curvature_1_per_m : float
        Centreline curvature, 1/m (positive: left turn).
    offset_m : float
        Lateral offset of the path from the centreline, m (positive left).
    parameters : mapping, optional
        Static parameters (keys of :data:`~fsae_mbs.ocp.settings.PARAMETER_KEYS`, SI);
        default 0.

    Returns
    -------
    dict
        ``speed_m_per_s`` (along the path), ``success``, ``solver_status`` and the
        ``states`` and ``controls`` by name (SI).
    """
    nx, nu = len(STATE_NAMES), len(CONTROL_NAMES)
    values = parameter_values(parameters)
    y = ca.SX.sym("y", nx - 1 + nu)
    n_scaled = offset_m / STATE_SCALE[0]
    xs = ca.vertcat(n_scaled, y[: nx - 1])
    out = transcription.point(xs, y[nx - 1 :], values / PARAMETER_SCALE, curvature_1_per_m)
    n_eq = len(EQUALITY_NAMES)
    speed = xs[2] * STATE_SCALE[2] * ca.cos(xs[1] * STATE_SCALE[1]) - xs[3] * STATE_SCALE[
        3
    ] * ca.sin(xs[1] * STATE_SCALE[1])
    g = ca.vertcat(out[:nx], out[nx + 1 : nx + 1 + n_eq], out[nx + 1 + n_eq :])
    solver = ca.nlpsol(
        "steady",
        "ipopt",
        {"x": y, "f": -speed / 10.0, "g": g},
        {
            "print_time": False,
            "ipopt.print_level": 0,
            "ipopt.sb": "yes",
            "ipopt.tol": 1e-10,
            "ipopt.max_iter": 500,
        },
    )
    radius = 1.0 / max(abs(curvature_1_per_m), 1e-6)
    x_bounds, u_bounds = transcription.x_bounds, transcription.u_bounds
    low = np.concatenate([x_bounds[0][1:, 0], u_bounds[0][:, 0]])
    high = np.concatenate([x_bounds[1][1:, 0], u_bounds[1][:, 0]])
    n_in = len(INEQUALITY_NAMES)
    bounds = {
        "lbx": low,
        "ubx": high,
        "ubg": np.zeros(nx + n_eq + n_in),
        "lbg": np.r_[np.zeros(nx + n_eq), np.full(n_in, -np.inf)],
    }
    for lateral_g in STEADY_STATE_GUESSES_G:  # a nonconvex NLP: retry from other starts
        guess_speed = np.array(
            [min(math.sqrt(lateral_g * G_STANDARD * radius), MAX_GUESS_SPEED_M_PER_S)]
        )
        states, controls = centreline_guess(
            transcription.car, _Circle(curvature_1_per_m), np.zeros(1), guess_speed, aero_map
        )
        y0 = np.concatenate([states[1:, 0] / STATE_SCALE[1:], controls[:, 0] / CONTROL_SCALE])
        result = solver(x0=np.clip(y0, low, high), **bounds)
        stats = solver.stats()
        if stats["success"]:
            break
    y_opt = np.array(result["x"]).ravel()
    state_values = np.r_[offset_m, y_opt[: nx - 1] * STATE_SCALE[1:]]
    control_values = y_opt[nx - 1 :] * CONTROL_SCALE
    return {
        "speed_m_per_s": float(-result["f"]) * 10.0,
        "success": bool(stats["success"]),
        "solver_status": str(stats["return_status"]),
        "states": dict(zip(STATE_NAMES, state_values, strict=True)),
        "controls": dict(zip(CONTROL_NAMES, control_values, strict=True)),
    }


class _Circle:
    """The curvature look-up of a constant-curvature path (for the start points)."""

    closed = False

    def __init__(self, curvature_1_per_m: float):
        self.curvature = float(curvature_1_per_m)

    def curvature_at(self, s_m):
        return np.full(np.shape(s_m), self.curvature)
