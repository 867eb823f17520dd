"""The lap as an NLP: decision variables, collocation defects, path constraints, cost.

Frame: the track's curvilinear coordinates (arc length ``s``, lateral offset ``n``
positive left); the model's states and controls in the ISO 8855 vehicle frame of
:mod:`fsae_mbs.ocp.model`. The NLP works in scaled variables (the model's ``*_SCALE``);
bounds and values come in and go out in SI.

Decision vector ``w = [vec(Xs), vec(Us), P]`` (column-major: point by point, then the
static parameters), constraints ``g = [vec(defects), vec(equalities), vec(inequalities)]``
(defects and equalities ``= 0``, inequalities ``<= 0``), cost
``lap time + control-rate penalty``. The defects are the collocation scheme's
(:mod:`~fsae_mbs.ocp.collocation`); the derivatives either assembled from per-point AD
(:mod:`~fsae_mbs.ocp.derivatives`) or CasADi's own.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from fsae_mbs.errors import InputError
from fsae_mbs.ocp.collocation import CollocationGrid, to_casadi
from fsae_mbs.ocp.derivatives import AssembledDerivatives, Layout, rate_penalty
from fsae_mbs.ocp.model import (
    CONTROL_NAMES,
    CONTROL_SCALE,
    EQUALITY_NAMES,
    INEQUALITY_NAMES,
    PARAMETER_NAMES,
    PARAMETER_SCALE,
    STATE_NAMES,
    STATE_SCALE,
)
from fsae_mbs.ocp.settings import CENTRELINE_TOLERANCE_M, OcpSettings

DERIVATIVE_MODES = ("assembled", "expanded", "casadi")


class LapTranscription:
    """The NLP of one car model on one collocation grid of a track.

    Parameters
    ----------
    model : OcpModel
        The car's curvilinear double-track model (:func:`~fsae_mbs.ocp.model.build_model`).
    car : DoubleTrackCar
        Its numbers (half width, steer, force and wheel-load limits).
    tyre : TyreForces
        On the road of the problem (its slip and load ranges bound the controls).
    track : Track
        Resampled to the grid's step.
    grid : CollocationGrid
    settings : OcpSettings

    Attributes
    ----------
    nlp : dict
        ``x``, ``f``, ``g`` for :func:`casadi.nlpsol`.
    derivative_options : dict
        :func:`casadi.nlpsol` options of the derivatives (the assembled functions, or
        ``expand``).
    lbg, ubg : ndarray
        Constraint bounds.
    point : casadi.Function
        The model at one point in scaled variables (SX): ``[dx/ds, dt/ds, g_eq, g_in]``.
    lap_parts : casadi.Function
        ``w -> (lap time, control-rate penalty)``, s.
    """

    def __init__(self, model, car, tyre, track, grid: CollocationGrid, settings: OcpSettings):
        self.model, self.car, self.tyre, self.track, self.grid = model, car, tyre, track, grid
        self.settings = settings
        m = grid.n_points
        nx, nu, npar = len(STATE_NAMES), len(CONTROL_NAMES), len(PARAMETER_NAMES)
        self.sizes = (nx, nu, npar, m)
        self.layout = Layout(nx, nu, npar, m)
        self.curvature = track.curvature_at(grid.s_m)
        self.point = scaled_point_function(model)
        self._build()
        self._variable_bounds()

    # -- the NLP ----------------------------------------------------------------------
    def _build(self) -> None:
        grid, settings, layout = self.grid, self.settings, self.layout
        nx, nu, _, m = self.sizes
        n_eq, n_in = len(EQUALITY_NAMES), len(INEQUALITY_NAMES)
        curvature = self.curvature
        penalty = rate_penalty(
            layout,
            grid.neighbours,
            grid.neighbour_steps_m,
            {0: settings.steer_rate_weight, 1: settings.force_rate_weight},
        )
        point, derivatives = self.point, None
        if settings.derivatives == "assembled":
            derivatives = AssembledDerivatives(
                layout,
                point,
                n_eq,
                n_in,
                grid.defect_states,
                grid.defect_derivatives,
                grid.time_weights,
                penalty,
                curvature,
                compile_to_c=settings.compile_to_c,
            )
            point = derivatives.point
        elif settings.derivatives not in DERIVATIVE_MODES:
            raise InputError(
                f"unknown derivatives option {settings.derivatives!r} "
                f"({', '.join(DERIVATIVE_MODES)})",
                key="derivatives",
            )
        w = ca.MX.sym("w", layout.n_w)
        xs = ca.reshape(w[: nx * m], nx, m)
        us = ca.reshape(w[nx * m : (nx + nu) * m], nu, m)
        args = (xs, us, ca.repmat(w[(nx + nu) * m :], 1, m), ca.DM(curvature).T)
        out = point.map(m)(*args)
        defect = xs @ to_casadi(grid.defect_states) - out[:nx, :] @ to_casadi(
            grid.defect_derivatives
        )
        g_eq, g_in = out[nx + 1 : nx + 1 + n_eq, :], out[nx + 1 + n_eq :, :]
        # the objective needs dt/ds only: a much smaller function than the whole point
        dt_ds = derivatives.point_time.map(m)(*args) if derivatives else out[nx, :]
        lap_time = dt_ds @ ca.DM(grid.time_weights)
        regularisation = 0.5 * ca.dot(w, to_casadi(penalty) @ w)
        objective = lap_time + regularisation
        g = ca.veccat(defect, g_eq, g_in)
        self.g_sizes = (defect.numel(), g_eq.numel(), g_in.numel())
        self.lap_parts = ca.Function("lap_parts", [w], [lap_time, regularisation])
        self.derivative_options = {}
        if derivatives:
            self.derivative_options = derivatives.functions(objective, g, w)
        elif settings.derivatives == "expanded":
            self.derivative_options = {"expand": True}
        self.nlp = {"x": w, "f": objective, "g": g}
        n_zero = self.g_sizes[0] + self.g_sizes[1]
        self.lbg = np.concatenate([np.zeros(n_zero), np.full(self.g_sizes[2], -np.inf)])
        self.ubg = np.zeros(sum(self.g_sizes))

    @property
    def n_w(self) -> int:
        """Length of the decision vector."""
        return self.layout.n_w

    # -- bounds -----------------------------------------------------------------------
    def _variable_bounds(self) -> None:
        """Scaled bounds of the states and controls at every point."""
        nx, nu, npar, m = self.sizes
        settings, car, track = self.settings, self.car, self.track
        edge = car.half_width_m + settings.edge_margin_m
        left = track.interpolate(self.grid.s_m, track.width_left_m) - edge
        right = track.interpolate(self.grid.s_m, track.width_right_m) - edge
        if settings.centreline:
            left = right = np.full(m, CENTRELINE_TOLERANCE_M)
        if np.any(left < -right):
            where = float(self.grid.s_m[int(np.argmax(-right - left))])
            raise InputError(
                f"the track is narrower than the car ({2 * edge:.2f} m) near s = {where:.1f} m",
                file=track.source,
            )
        v_low, v_high = settings.speed_range_m_per_s(car)
        x_low = np.tile(np.array([0.0, -1.2, v_low, -8.0, -6.0])[:, None], m)
        x_high = np.tile(np.array([0.0, 1.2, v_high, 8.0, 6.0])[:, None], m)
        x_low[0], x_high[0] = -right, left
        tyre_range = self.tyre.ranges
        fz_low = max(tyre_range["fz"][0], 20.0)
        wheel_load = car.max_wheel_load_n or 6.0 * car.mass_kg * car.gravity_m_per_s2 / 4.0
        fz_high = min(tyre_range["fz"][1], wheel_load)
        slip = min(settings.max_slip_ratio, -tyre_range["kappa"][0], tyre_range["kappa"][1])
        u_low = np.array([-car.max_steer_rad, -car.max_brake_force_n, -slip, -slip, *[fz_low] * 4])
        u_high = np.array(
            [car.max_steer_rad, float(car.drive_forces_n.max()), slip, slip, *[fz_high] * 4]
        )
        self.x_bounds = (x_low / STATE_SCALE[:, None], x_high / STATE_SCALE[:, None])
        self.u_bounds = (
            np.tile((u_low / CONTROL_SCALE)[:, None], m),
            np.tile((u_high / CONTROL_SCALE)[:, None], m),
        )

    def bounds_vector(self, free_indices, fixed_values, parameter_bounds, start_state=None):
        """Bounds of ``w``: the free parameters between ``parameter_bounds`` (SI, low and
        high arrays), the others held at ``fixed_values`` (SI); an open track's start point
        held at ``start_state`` (SI) when given."""
        x_low, x_high = (b.copy() for b in self.x_bounds)
        if start_state is not None and self.grid.start_index is not None:
            x_low[:, self.grid.start_index] = x_high[:, self.grid.start_index] = (
                np.asarray(start_state) / STATE_SCALE
            )
        p_low_si, p_high_si = parameter_bounds
        p_low, p_high = fixed_values.copy(), fixed_values.copy()
        for index in free_indices:
            p_low[index], p_high[index] = p_low_si[index], p_high_si[index]
        lbx = np.concatenate(
            [x_low.ravel("F"), self.u_bounds[0].ravel("F"), p_low / PARAMETER_SCALE]
        )
        ubx = np.concatenate(
            [x_high.ravel("F"), self.u_bounds[1].ravel("F"), p_high / PARAMETER_SCALE]
        )
        return lbx, ubx

    # -- vectors ----------------------------------------------------------------------
    def pack(self, states, controls, parameters) -> np.ndarray:
        """``w`` of states and controls (rows by name, a column a point) and parameters, SI."""
        return np.concatenate(
            [
                (states / STATE_SCALE[:, None]).ravel("F"),
                (controls / CONTROL_SCALE[:, None]).ravel("F"),
                parameters / PARAMETER_SCALE,
            ]
        )

    def unpack(self, w) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """States, controls (rows by name, a column a point) and parameters of ``w``, SI."""
        nx, nu, npar, m = self.sizes
        states = w[: nx * m].reshape((nx, m), order="F") * STATE_SCALE[:, None]
        controls = w[nx * m : (nx + nu) * m].reshape((nu, m), order="F") * CONTROL_SCALE[:, None]
        return states, controls, w[-npar:] * PARAMETER_SCALE


def scaled_point_function(model) -> ca.Function:
    """The model at one point in the NLP's scaled variables (SX)."""
    xs = ca.SX.sym("xs", len(STATE_NAMES))
    us = ca.SX.sym("us", len(CONTROL_NAMES))
    ps = ca.SX.sym("ps", len(PARAMETER_NAMES))
    kappa = ca.SX.sym("curvature")
    dx_ds, dt_ds, g_eq, g_in = model.node(
        xs * STATE_SCALE, us * CONTROL_SCALE, ps * PARAMETER_SCALE, kappa
    )
    out = ca.vertcat(dx_ds / STATE_SCALE, dt_ds, g_eq, g_in)
    return ca.Function("ocp_point", [xs, us, ps, kappa], [out])
