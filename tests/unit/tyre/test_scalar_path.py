"""The scalar ``math`` path against the vectorised numpy path, and its speed."""

from __future__ import annotations

import numpy as np
import pytest

from fsae_mbs.tyre import Pac2002Tyre

TOLERANCE = 1e-9  # scalar and vectorised paths agree to 1e-9 (relative, floor 1e-9 of FNOMIN)


def _random_inputs(tyre, n=400, seed=3):
    rng = np.random.default_rng(seed)
    fnom = tyre.nominal_load
    return (
        rng.uniform(-0.1, 2.5, n) * fnom,  # includes no-load, below FZMIN and high loads
        rng.uniform(-1.2, 1.2, n),  # beyond the slip-ratio range too
        rng.uniform(-0.6, 0.6, n),
        rng.uniform(-0.15, 0.15, n),
        rng.uniform(-20.0, 30.0, n),  # forward, backward and low speed
    )


def _compare(tyre, pressure=None):
    inputs = _random_inputs(tyre)
    vector = tyre.evaluate(*inputs, pressure=pressure)
    point = tyre.operating_point(pressure)
    scale = 1e-9 * tyre.nominal_load
    for i, args in enumerate(zip(*inputs, strict=True)):
        scalar = point.forces(*(float(a) for a in args))
        for name, value in zip(("fx", "fy", "mz", "mx", "my"), scalar, strict=True):
            expected = float(getattr(vector, name)[i])
            assert abs(value - expected) <= TOLERANCE * max(abs(expected), scale), (name, args)


def test_fsae_tyre_paths_agree(fsae):
    _compare(fsae)
    _compare(fsae, pressure=95e3)
    _compare(fsae.with_road_friction(0.75))


def test_mf52_reference_tyre_paths_agree(mf52):
    _compare(mf52)


def test_mf61_tyre_paths_agree_including_mirroring(mf61):
    _compare(mf61, pressure=100e3)
    _compare(mf61.for_side("right"))


@pytest.mark.parametrize("side", ["left", "right"])
def test_longitudinal_force_is_the_fx_of_forces(mf61, fsae, side):
    """The slope's cheap path gives the same Fx as the full evaluation, bit for bit."""
    for tyre in (fsae, mf61.for_side(side)):
        point = tyre.operating_point()
        for args in zip(*_random_inputs(tyre), strict=True):
            args = tuple(float(a) for a in args)
            assert point.longitudinal_force(*args) == point.forces(*args)[0], args


def test_operating_points_are_cached_per_pressure(fsae):
    assert fsae.operating_point(80e3) is fsae.operating_point(80e3)
    assert fsae.operating_point(80e3) is not fsae.operating_point(90e3)


def test_scalar_path_rejects_nan_cheaply(fsae):
    from fsae_mbs.errors import InputError

    forces = fsae.operating_point().forces
    for position in range(5):
        args = [700.0, 0.0, 0.0, 0.0, 10.0]
        args[position] = float("nan")
        with pytest.raises(InputError, match="NaN"):
            forces(*args)


def test_scalar_outputs_are_finite_at_standstill_and_zero_load(fsae):
    forces = fsae.operating_point().forces
    for args in (
        (0.0, 0.0, 0.0, 0.0, 0.0),
        (700.0, -1.0, 1.5, 0.2, 0.0),
        (5.0, 1.0, -1.5, -0.2, 0.0),
    ):
        assert all(np.isfinite(forces(*args)))


def test_from_coefficients_rebuilds_the_same_tyre(fsae):
    rebuilt = Pac2002Tyre.from_coefficients(fsae.coefficients, fittyp=fsae.fittyp)
    assert rebuilt.forces_scalar(800.0, 0.05, 0.05, 0.02, 12.0) == fsae.forces_scalar(
        800.0, 0.05, 0.05, 0.02, 12.0
    )


@pytest.mark.parametrize("name", ["fsae", "mf52", "mf61"])
def test_scalar_relaxation_lengths_match(name, request):
    """The per-step relaxation lengths equal the vectorised ones (MF 5.2 and MF 6.1)."""
    tyre = request.getfixturevalue(name)
    point = tyre.operating_point(tyre.inflation_pressure)
    for fz in (0.0, 0.3 * tyre.nominal_load, tyre.nominal_load, 2.2 * tyre.nominal_load):
        for gamma in (-0.05, 0.0, 0.08):
            out = tyre.evaluate(fz, 0.0, 0.0, gamma)
            sigma_kappa, sigma_alpha = point.relaxation_lengths(fz, gamma)
            assert sigma_kappa == pytest.approx(float(out.sigma_kappa), rel=1e-12, abs=1e-15)
            assert sigma_alpha == pytest.approx(float(out.sigma_alpha), rel=1e-12, abs=1e-15)
