"""Collocation grids along arc length: exactness on polynomials, quadrature, wrap-around."""

from __future__ import annotations

import numpy as np
import pytest

from fsae_mbs.errors import InputError
from fsae_mbs.ocp.collocation import build_grid, radau_coefficients


def _defects(grid, x, dx):
    """Defects X A - F B of the scalar trajectory x(s) with derivative dx(s)."""
    s = grid.s_m
    return x(s) @ grid.defect_states - dx(s) @ grid.defect_derivatives


def test_radau_degree_one_is_implicit_euler():
    tau, c, b = radau_coefficients(1)
    np.testing.assert_allclose(tau, [0.0, 1.0])
    np.testing.assert_allclose(c, [[-1.0], [1.0]])
    np.testing.assert_allclose(b, [1.0])


@pytest.mark.parametrize("degree", [1, 2, 3, 4])
def test_radau_is_exact_for_polynomials_of_its_degree(degree):
    """Radau collocation of degree d integrates x' exactly for x of degree d (open grid)."""
    nodes = np.array([0.0, 0.7, 1.5, 2.0, 3.1])
    grid = build_grid(nodes, 3.1, closed=False, scheme="radau", degree=degree)
    coefficients = np.arange(1, degree + 2) / 3.0
    poly = np.polynomial.Polynomial(coefficients)
    scale = np.max(np.abs(poly(grid.s_m)))
    assert np.max(np.abs(_defects(grid, poly, poly.deriv()))) < 1e-13 * scale
    # the quadrature of a degree 2d-2 polynomial is exact too (the lap-time integral)
    q = np.polynomial.Polynomial(np.ones(2 * degree - 1))
    assert grid.time_weights @ q(grid.s_m) == pytest.approx(q.integ()(3.1) - q.integ()(0.0))


def test_trapezoidal_is_exact_for_straight_lines_and_wraps_a_loop():
    nodes = np.linspace(0.0, 9.0, 10)
    grid = build_grid(nodes, 10.0, closed=True, scheme="trapezoidal")
    # a closed loop of length 10: constant x has zero defects, the weights sum to the lap
    assert np.max(np.abs(_defects(grid, lambda s: 0 * s + 2.0, lambda s: 0 * s))) < 1e-15
    assert grid.time_weights.sum() == pytest.approx(10.0)
    assert grid.defect_states.shape == (10, 10)  # the last interval closes the loop
    open_grid = build_grid(nodes, 9.0, closed=False, scheme="trapezoidal")
    line = np.polynomial.Polynomial([1.0, -0.5])
    assert np.max(np.abs(_defects(open_grid, line, line.deriv()))) < 1e-14


def test_closed_radau_grid_is_periodic():
    """On a loop, a periodic trajectory's defects shrink at the scheme's order."""
    errors = []
    for count in (10, 20):
        nodes = np.linspace(0.0, 1.0, count, endpoint=False)
        grid = build_grid(nodes, 1.0, closed=True, scheme="radau", degree=2)
        x = lambda s: np.sin(2 * np.pi * s)  # noqa: E731
        dx = lambda s: 2 * np.pi * np.cos(2 * np.pi * s)  # noqa: E731
        errors.append(np.max(np.abs(_defects(grid, x, dx))))
        assert grid.time_weights.sum() == pytest.approx(1.0)
    assert errors[1] < errors[0] / 6.0  # halving h: about 2^3 smaller (third order)


def test_unknown_scheme_is_an_input_error():
    with pytest.raises(InputError, match="unknown scheme"):
        build_grid(np.arange(3.0), 3.0, True, "euler")
