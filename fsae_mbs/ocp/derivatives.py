"""Exact NLP derivatives of the collocation problem, assembled from per-point functions.

Frame: none (pure numerics on the scaled decision vector of
:class:`~fsae_mbs.ocp.transcription.LapTranscription`).

The NLP is separable by grid point: every nonlinear term belongs to one point ``k`` and
depends only on that point's scaled states and controls ``z_k`` and on the static
parameters ``P``. So the constraint Jacobian, the objective gradient and the Hessian of
the Lagrangian are affine maps of the *per-point* derivatives, which CasADi computes by
automatic differentiation of one small SX function (the model at one point) and
evaluates with ``Function.map`` over the grid. The assembly maps are constant sparse
matrices found once here: ``nonzeros = T @ per_point_nonzeros + c``. This gives the same
exact derivatives as letting CasADi differentiate the whole (expanded) NLP graph, at a
small fraction of the set-up time (tested against it in the unit tests). The objective's
gradient comes from ``dt/ds``'s own per-point gradient (55 operations for the FSAE car,
against 4654 for the point Jacobian). The per-point functions can be compiled to C
(:mod:`~fsae_mbs.ocp.compiled`): four to eight times faster evaluations.

Decision vector ``w = [vec(Xs), vec(Us), P]`` (column-major: point by point), constraints
``g = [vec(defects), vec(equalities), vec(inequalities)]``, objective
``f = sum_k w_k dt/ds_k + w' Q w / 2`` (quadrature weights ``w_k``, a constant quadratic
control-rate penalty ``Q``).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import scipy.sparse as sp

from fsae_mbs.ocp.compiled import compiled


@dataclass(frozen=True)
class Layout:
    """Sizes of the NLP and where each point's variables sit in ``w``.

    Attributes
    ----------
    nx, nu, np_ : int
        States, controls and static parameters per point.
    m : int
        Grid points.
    """

    nx: int
    nu: int
    np_: int
    m: int

    @property
    def nz(self) -> int:
        return self.nx + self.nu

    @property
    def n_w(self) -> int:
        return self.nz * self.m + self.np_

    def columns(self) -> np.ndarray:
        """``cols[k, a]``: index in ``w`` of local variable ``a`` (x, u, then P) at point k."""
        k = np.arange(self.m)[:, None]
        x = k * self.nx + np.arange(self.nx)[None, :]
        u = self.nx * self.m + k * self.nu + np.arange(self.nu)[None, :]
        p = np.broadcast_to(self.nz * self.m + np.arange(self.np_), (self.m, self.np_))
        return np.hstack([x, u, p])


def _affine_map(
    rows,
    cols,
    coefficients,
    sources,
    n_rows,
    n_cols,
    n_sources,
    const_rows=(),
    const_cols=(),
    const_values=(),
):
    """Sparsity of a matrix whose nonzeros are ``T @ sources + c``, and T, c.

    Each triplet ``(row, col, coefficient, source)`` adds ``coefficient * v[source]`` to
    entry ``(row, col)``; constant triplets add a number. Entries are ordered
    column-major, as CasADi stores them.
    """
    rows = np.concatenate([np.asarray(rows, int), np.asarray(const_rows, int)])
    cols = np.concatenate([np.asarray(cols, int), np.asarray(const_cols, int)])
    keys, inverse = np.unique(cols * n_rows + rows, return_inverse=True)
    n_var = len(np.asarray(coefficients))
    nz_rows, nz_cols = keys % n_rows, keys // n_rows
    t = sp.csc_matrix(
        (np.asarray(coefficients, float), (inverse[:n_var], np.asarray(sources, int))),
        shape=(keys.size, n_sources),
    )
    c = np.zeros(keys.size)
    np.add.at(c, inverse[n_var:], np.asarray(const_values, float))
    colind = np.searchsorted(nz_cols, np.arange(n_cols + 1))
    sparsity = ca.Sparsity(n_rows, n_cols, colind.tolist(), nz_rows.tolist())
    return sparsity, t, c


def _dm(matrix) -> ca.DM:
    csc = sp.csc_matrix(matrix)
    pattern = ca.Sparsity(csc.shape[0], csc.shape[1], csc.indptr.tolist(), csc.indices.tolist())
    return ca.DM(pattern, csc.data.tolist())


def _local_nonzeros(matrix: ca.SX) -> tuple[ca.SX, np.ndarray, np.ndarray]:
    """The structural nonzeros of an SX matrix as a column, and their (row, col)."""
    rows, cols = matrix.sparsity().get_triplet()
    return ca.vertcat(*matrix.nonzeros()), np.array(rows, int), np.array(cols, int)


class AssembledDerivatives:
    """grad_f, jac_g and hess_lag Functions for ``nlpsol`` (see the module doc).

    Parameters
    ----------
    layout : Layout
    point : casadi.Function
        ``(xs, us, ps, curvature) -> out``: the scaled model at one point, ``out =
        [F (nx); dt/ds; equalities (ne); inequalities (ni)]`` with ``F`` the scaled state
        derivatives.
    n_eq, n_in : int
        Equalities and inequalities per point.
    defect_a, defect_b : scipy sparse (m, K)
        Collocation operators: scaled defects ``Xs A - F B``.
    weights : ndarray (m,)
        Quadrature weights of dt/ds.
    penalty : scipy sparse (n_w, n_w)
        ``Q`` of the quadratic penalty ``w' Q w / 2``.
    curvature : ndarray (m,)
        Track curvature at every point, 1/m.
    compile_to_c : bool
        Compile the per-point functions to C (:mod:`~fsae_mbs.ocp.compiled`).

    Attributes
    ----------
    point, point_time : casadi.Function
        The model at one point, and its ``dt/ds`` alone (the objective needs only that,
        a small part of the point), compiled when asked.
    """

    def __init__(
        self,
        layout: Layout,
        point: ca.Function,
        n_eq: int,
        n_in: int,
        defect_a,
        defect_b,
        weights,
        penalty,
        curvature,
        compile_to_c: bool = False,
    ):
        self.layout, self.n_eq, self.n_in = layout, n_eq, n_in
        self.a, self.b = sp.csc_matrix(defect_a), sp.csc_matrix(defect_b)
        self.weights = np.asarray(weights, float)
        self.penalty = sp.csc_matrix(penalty)
        self.curvature = np.asarray(curvature, float).reshape(1, -1)
        nx, nu, np_ = layout.nx, layout.nu, layout.np_
        xs, us, ps, kappa = (
            ca.SX.sym(n, k) for n, k in (("xs", nx), ("us", nu), ("ps", np_), ("kappa", 1))
        )
        zp, inputs = ca.vertcat(xs, us, ps), [xs, us, ps, kappa]
        out = point(*inputs)
        self.n_out = out.numel()
        jac_nz, self.jac_rows, self.jac_cols = _local_nonzeros(ca.jacobian(out, zp))
        time_nz, _, self.time_cols = _local_nonzeros(ca.jacobian(out[nx], zp))
        multipliers = ca.SX.sym("mult", self.n_out)
        hess = ca.hessian(ca.dot(multipliers, out), zp)[0]
        hess_nz, self.hess_rows, self.hess_cols = _local_nonzeros(hess)
        functions = [
            ca.Function("ocp_point", inputs, [out]),
            ca.Function("ocp_point_time", inputs, [out[nx]]),
            ca.Function("ocp_point_time_grad", inputs, [time_nz]),
            ca.Function("ocp_point_jac", inputs, [jac_nz]),
            ca.Function("ocp_point_hess", [*inputs, multipliers], [hess_nz]),
        ]
        if compile_to_c:
            functions = compiled(functions, prefix="fsae_mbs_ocp")
        (
            self.point,
            self.point_time,
            self.point_time_gradient,
            self.point_jacobian,
            self.point_hessian,
        ) = functions
        self._build_jacobian_map()
        self._build_gradient_map()
        self._build_hessian_map()

    # -- assembly maps ------------------------------------------------------------------------
    @property
    def n_defects(self) -> int:
        return self.layout.nx * self.b.shape[1]

    @property
    def n_g(self) -> int:
        return self.n_defects + (self.n_eq + self.n_in) * self.layout.m

    def _build_jacobian_map(self) -> None:
        lay, nnz = self.layout, self.jac_rows.size
        cols = lay.columns()
        n_src = nnz * lay.m
        rows, gcols, coefs, srcs = [], [], [], []
        b = self.b.tocsr()
        for k in range(lay.m):
            src = k * nnz + np.arange(nnz)
            local_out, local_var = self.jac_rows, self.jac_cols
            target = cols[k, local_var]
            is_f = local_out < lay.nx
            # state-derivative entries feed every collocation equation that uses point k
            start, end = b.indptr[k], b.indptr[k + 1]
            for j, value in zip(b.indices[start:end], b.data[start:end], strict=True):
                rows.append(j * lay.nx + local_out[is_f])
                gcols.append(target[is_f])
                coefs.append(np.full(is_f.sum(), -value))
                srcs.append(src[is_f])
            is_eq = (local_out > lay.nx) & (local_out <= lay.nx + self.n_eq)
            rows.append(self.n_defects + k * self.n_eq + local_out[is_eq] - lay.nx - 1)
            gcols.append(target[is_eq])
            coefs.append(np.ones(is_eq.sum()))
            srcs.append(src[is_eq])
            is_in = local_out > lay.nx + self.n_eq
            rows.append(
                self.n_defects
                + lay.m * self.n_eq
                + k * self.n_in
                + local_out[is_in]
                - lay.nx
                - 1
                - self.n_eq
            )
            gcols.append(target[is_in])
            coefs.append(np.ones(is_in.sum()))
            srcs.append(src[is_in])
        # constant part: d(Xs A)/dXs
        a = self.a.tocoo()
        state = np.arange(lay.nx)
        const_rows = (a.col[:, None] * lay.nx + state[None, :]).ravel()
        const_cols = (a.row[:, None] * lay.nx + state[None, :]).ravel()
        const_values = np.repeat(a.data, lay.nx)
        self.jac_sparsity, self.jac_t, self.jac_c = _affine_map(
            np.concatenate(rows),
            np.concatenate(gcols),
            np.concatenate(coefs),
            np.concatenate(srcs),
            self.n_g,
            lay.n_w,
            n_src,
            const_rows,
            const_cols,
            const_values,
        )

    def _build_gradient_map(self) -> None:
        """The lap time's gradient: dt/ds's per-point gradients times the weights."""
        lay, nnz = self.layout, self.time_cols.size
        targets = lay.columns()[:, self.time_cols]
        self.grad_sparsity, self.grad_t, _ = _affine_map(
            targets.ravel(),
            np.zeros(targets.size, int),
            np.repeat(self.weights, nnz),
            np.arange(targets.size),
            lay.n_w,
            1,
            nnz * lay.m,
        )

    def _build_hessian_map(self) -> None:
        lay, nnz = self.layout, self.hess_rows.size
        cols = lay.columns()
        hr, hc, srcs = [], [], []
        for k in range(lay.m):
            r, c = cols[k, self.hess_rows], cols[k, self.hess_cols]
            upper = r <= c
            hr.append(r[upper])
            hc.append(c[upper])
            srcs.append(k * nnz + np.flatnonzero(upper))
        q = sp.triu(self.penalty).tocoo()
        hr, hc, srcs = (np.concatenate(v) for v in (hr, hc, srcs))
        self.hess_sparsity, self.hess_t, _ = _affine_map(
            hr,
            hc,
            np.ones(hr.size),
            srcs,
            lay.n_w,
            lay.n_w,
            nnz * lay.m,
            q.row,
            q.col,
            np.zeros(q.nnz),
        )
        # the penalty's Hessian (times lam_f) as a second constant map onto the same pattern
        keys = np.asarray(self.hess_sparsity.get_col()) * lay.n_w + np.asarray(
            self.hess_sparsity.row()
        )
        position = np.searchsorted(keys, q.col * lay.n_w + q.row)
        self.hess_penalty = np.zeros(keys.size)
        np.add.at(self.hess_penalty, position, q.data)

    # -- the Functions ------------------------------------------------------------------------
    def _point_arguments(self, w: ca.MX):
        lay = self.layout
        xs = ca.reshape(w[: lay.nx * lay.m], lay.nx, lay.m)
        us = ca.reshape(w[lay.nx * lay.m : lay.nz * lay.m], lay.nu, lay.m)
        ps = ca.repmat(w[lay.nz * lay.m :], 1, lay.m)
        return xs, us, ps, ca.DM(self.curvature)

    def functions(self, objective: ca.MX, constraints: ca.MX, w: ca.MX) -> dict[str, ca.Function]:
        """``{"grad_f", "jac_g", "hess_lag"}`` for ``nlpsol`` options.

        ``objective`` and ``constraints`` are the NLP's MX expressions of ``w`` (their values
        are returned alongside the derivatives, as nlpsol expects).
        """
        lay = self.layout
        p = ca.MX.sym("p", 0)
        args = self._point_arguments(w)
        jac_values = ca.vec(self.point_jacobian.map(lay.m)(*args))
        penalty = _dm(self.penalty)
        grad_nz = _dm(self.grad_t) @ ca.vec(self.point_time_gradient.map(lay.m)(*args))
        gradient = ca.densify(ca.MX(self.grad_sparsity, grad_nz) + penalty @ w)  # IPOPT: dense
        jac_nz = _dm(self.jac_t) @ jac_values + ca.DM(self.jac_c)
        jacobian = ca.MX(self.jac_sparsity, jac_nz)
        lam_f = ca.MX.sym("lam_f")
        lam_g = ca.MX.sym("lam_g", self.n_g)
        defect_multipliers = ca.reshape(lam_g[: self.n_defects], lay.nx, self.b.shape[1])
        mu = -defect_multipliers @ _dm(self.b.T)
        eq_end = self.n_defects + self.n_eq * lay.m
        lam_eq = ca.reshape(lam_g[self.n_defects : eq_end], self.n_eq, lay.m)
        lam_in = ca.reshape(lam_g[eq_end:], self.n_in, lay.m)
        time_weights = lam_f * ca.DM(self.weights).T
        multipliers = ca.vertcat(mu, time_weights, lam_eq, lam_in)
        hess_values = ca.vec(self.point_hessian.map(lay.m)(*args, multipliers))
        hess_nz = _dm(self.hess_t) @ hess_values + lam_f * ca.DM(self.hess_penalty)
        hessian = ca.MX(self.hess_sparsity, hess_nz)
        return {
            "grad_f": ca.Function("grad_f", [w, p], [objective, gradient]),
            "jac_g": ca.Function("jac_g", [w, p], [constraints, jacobian]),
            "hess_lag": ca.Function("hess_lag", [w, p, lam_f, lam_g], [hessian]),
        }


def rate_penalty(
    layout: Layout, pairs: np.ndarray, steps: np.ndarray, weights: dict[int, float]
) -> sp.csc_matrix:
    """``Q`` of ``sum_rows weight * sum_pairs (u_j - u_i)^2 / ds = w' Q w / 2`` (scaled u).

    Parameters
    ----------
    pairs : ndarray (j, 2)
        Consecutive grid points.
    steps : ndarray (j,)
        Arc length between them, m.
    weights : dict
        Control row -> weight.
    """
    rows, cols, values = [], [], []
    for row, weight in weights.items():
        if weight == 0.0:
            continue
        first = layout.nx * layout.m + pairs[:, 0] * layout.nu + row
        second = layout.nx * layout.m + pairs[:, 1] * layout.nu + row
        c = 2.0 * weight / np.asarray(steps, float)
        rows += [first, second, first, second]
        cols += [first, second, second, first]
        values += [c, c, -c, -c]
    if not rows:
        return sp.csc_matrix((layout.n_w, layout.n_w))
    return sp.csc_matrix(
        (np.concatenate(values), (np.concatenate(rows), np.concatenate(cols))),
        shape=(layout.n_w, layout.n_w),
    )
