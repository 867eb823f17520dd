"""Direct collocation along arc length: the grid of points and its linear operators.

Frame: the track's curvilinear coordinates (arc length ``s`` along the centreline).

Both schemes put the states and controls at a set of points along ``s`` and write the
dynamics ``dx/ds = f(x, u)`` at those points as linear combinations of states and
derivatives, ``defect = X A - F B`` (``X``, ``F``: rows = states, columns = points), and
the lap time as ``T = dt/ds w`` (quadrature weights ``w``):

- ``"trapezoidal"``: points at the track nodes; ``x_{k+1} - x_k = h/2 (f_k + f_{k+1})``.
- ``"radau"``: Legendre-Gauss-Radau collocation of degree ``d`` on each interval between
  nodes (points at the ``d`` Radau roots, the last one at the interval end, which is the
  next interval's start); ``sum_i C_ij x_i = h f_j`` with the Lagrange derivative matrix.

On a closed track the grid wraps around (periodic states and controls); on an open track
an extra point holds the start state, and the grid ends at the last node.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import scipy.sparse as sp

from fsae_mbs.errors import InputError

SCHEMES = ("trapezoidal", "radau")


@dataclass(frozen=True)
class CollocationGrid:
    """Points along the track and the operators of one scheme.

    Attributes
    ----------
    scheme : str
    degree : int
        Collocation points per interval (1 for trapezoidal).
    s_m : ndarray, shape (m,)
        Arc length of every point, m.
    defect_states : scipy.sparse matrix, shape (m, k)
        ``A``: defects are ``X A - F B``, one column per collocation equation.
    defect_derivatives : scipy.sparse matrix, shape (m, k)
        ``B``.
    time_weights : ndarray, shape (m,)
        Quadrature weights of ``dt/ds`` for the lap time, m.
    neighbours : ndarray, shape (j, 2)
        Index pairs of consecutive points (for control-rate penalties).
    neighbour_steps_m : ndarray, shape (j,)
        Arc length between each pair, m.
    start_index : int or None
        The point holding the start state of an open track (None when closed).
    """

    scheme: str
    degree: int
    s_m: np.ndarray
    defect_states: sp.csc_matrix
    defect_derivatives: sp.csc_matrix
    time_weights: np.ndarray
    neighbours: np.ndarray
    neighbour_steps_m: np.ndarray
    start_index: int | None

    @property
    def n_points(self) -> int:
        return int(self.s_m.size)


def build_grid(
    nodes_s_m: np.ndarray, length_m: float, closed: bool, scheme: str, degree: int = 3
) -> CollocationGrid:
    """The collocation grid on nodes at arc lengths ``nodes_s_m`` (m).

    Parameters
    ----------
    nodes_s_m : ndarray
        Increasing node positions, m (closed: the lap closes from the last node to
        ``length_m``).
    length_m : float
        Lap or track length, m.
    closed : bool
    scheme : str
        ``"trapezoidal"`` or ``"radau"``.
    degree : int
        Radau degree (points per interval), 1-9.
    """
    nodes = np.asarray(nodes_s_m, dtype=float)
    ends = np.append(nodes, length_m) if closed else nodes
    steps = np.diff(ends)
    if scheme == "trapezoidal":
        return _trapezoidal(nodes, steps, closed)
    if scheme == "radau":
        if not 1 <= degree <= 9:
            raise InputError(f"Radau degree must be 1-9, got {degree}", key="radau_degree")
        return _radau(nodes, steps, closed, degree)
    raise InputError(f"unknown scheme {scheme!r} (known: {', '.join(SCHEMES)})", key="scheme")


def _trapezoidal(nodes, steps, closed) -> CollocationGrid:
    m = nodes.size
    k = steps.size
    start = np.arange(k)
    end = (start + 1) % m
    cols = np.arange(k)
    a = sp.csc_matrix(
        (np.r_[-np.ones(k), np.ones(k)], (np.r_[start, end], np.r_[cols, cols])), shape=(m, k)
    )
    b = sp.csc_matrix((np.r_[steps, steps] / 2.0, (np.r_[start, end], np.r_[cols, cols])), (m, k))
    weights = np.zeros(m)
    np.add.at(weights, start, steps / 2.0)
    np.add.at(weights, end, steps / 2.0)
    pairs = np.column_stack([start, end])
    return CollocationGrid(
        "trapezoidal", 1, nodes, a, b, weights, pairs, steps, None if closed else 0
    )


def radau_coefficients(degree: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Radau points ``tau`` (0 < tau <= 1), derivative matrix ``C`` and weights ``B``.

    ``C[i, j]`` is the derivative at ``tau_j`` (j = 1..d) of the Lagrange polynomial of
    point ``i`` on the d + 1 points ``0, tau_1..tau_d`` (i = 0 is ``tau = 0``); ``B[j]`` are
    the Radau quadrature weights on ``tau_1..tau_d`` over [0, 1] (exact to degree 2d - 2).
    """
    tau = np.append(0.0, ca.collocation_points(degree, "radau"))
    c = np.zeros((degree + 1, degree))
    for i in range(degree + 1):
        c[i] = np.polyder(_lagrange(tau, i))(tau[1:])
    weights = np.array([np.polyint(_lagrange(tau[1:], j))(1.0) for j in range(degree)])
    return tau, c, weights


def _lagrange(points: np.ndarray, i: int) -> np.poly1d:
    """The Lagrange basis polynomial of ``points[i]``."""
    basis = np.poly1d([1.0])
    for r, point in enumerate(points):
        if r != i:
            basis *= np.poly1d([1.0, -point]) / (points[i] - point)
    return basis


def _radau(nodes, steps, closed, d) -> CollocationGrid:
    tau, c, quad = radau_coefficients(d)
    k = steps.size
    offset = 0 if closed else 1  # an open track stores the start state at point 0
    m = k * d + offset
    s = np.concatenate([nodes[i] + tau[1:] * steps[i] for i in range(k)])
    if not closed:
        s = np.append(nodes[0], s)

    def index(interval, i):  # point of collocation node i (0..d) of an interval
        if i == 0:
            return (interval * d - 1) % m if closed else interval * d
        return interval * d + i - 1 + offset

    rows_a, cols, vals_a, rows_b, vals_b = [], [], [], [], []
    weights = np.zeros(m)
    for interval in range(k):
        for j in range(d):
            col = interval * d + j
            for i in range(d + 1):
                rows_a.append(index(interval, i))
                cols.append(col)
                vals_a.append(c[i, j])
            rows_b.append(index(interval, j + 1))
            vals_b.append(steps[interval])
            weights[index(interval, j + 1)] += steps[interval] * quad[j]
    a = sp.csc_matrix((vals_a, (rows_a, cols)), shape=(m, k * d))
    b = sp.csc_matrix((vals_b, (rows_b, np.arange(k * d))), shape=(m, k * d))
    order = np.arange(m)
    pairs = (
        np.column_stack([order, (order + 1) % m])
        if closed
        else np.column_stack([order[:-1], order[1:]])
    )
    gaps = (
        np.diff(np.append(s, s[0] + (nodes[-1] + steps[-1] - nodes[0]))) if closed else np.diff(s)
    )
    return CollocationGrid("radau", d, s, a, b, weights, pairs, gaps, None if closed else 0)


def to_casadi(matrix: sp.spmatrix) -> ca.DM:
    """A scipy sparse matrix as a sparse CasADi DM."""
    csc = sp.csc_matrix(matrix)
    sparsity = ca.Sparsity(csc.shape[0], csc.shape[1], csc.indptr.tolist(), csc.indices.tolist())
    return ca.DM(sparsity, csc.data.tolist())
