"""The scalar vertical, rolling-radius and slip-stiffness functions against the vectorised tyre.

Reference: ``Pac2002Tyre.vertical_force``, ``vertical_stiffness``, ``deflection`` /
``loaded_radius``, ``effective_rolling_radius`` and ``evaluate(...).kxk``, the numpy
definitions the multibody model's per-step copies (``OperatingPoint``) must reproduce to
1e-9 relative. Files: the package's FSAE tyre, the MFeval MF 5.2 and MF 6.1 files
(``tests/data/tyre``), and the FSAE tyre with the terms all three files leave
at their neutral values switched on (Q_FZ2, Q_RE0, Q_V1, PPX2, LKX), so every term is
exercised.
"""

from __future__ import annotations

import pytest

TOLERANCE = 1e-9  # relative, as the scalar force path (test_scalar_path.py)
#: loads as fractions of FNOMIN: tension, zero, below FZMIN, normal, above FZMAX
LOAD_FRACTIONS = (-0.1, 0.0, 0.005, 0.04, 0.3, 1.0, 1.8, 5.0)
#: deflections as fractions of R0: off the road, touching, in contact
DEFLECTION_FRACTIONS = (-0.01, 0.0, 0.002, 0.02, 0.05, 0.1)
RATES_M_PER_S = (-0.5, 0.0, 0.3)
SPINS_RAD_PER_S = (-50.0, 0.0, 30.0, 80.0)


def _quadratic_fsae(fsae):
    return fsae.with_coefficients(Q_FZ2=8.0, Q_RE0=0.995, Q_V1=4e-4, PPX2=-0.3, LKX=0.9)


@pytest.fixture(params=["fsae", "fsae_quadratic", "mf52", "mf61"])
def tyre(request):
    if request.param == "fsae_quadratic":
        return _quadratic_fsae(request.getfixturevalue("fsae"))
    return request.getfixturevalue(request.param)


def _pressures(tyre):
    """Three pressures across the file's range (the default alone without a model)."""
    if not tyre.has_pressure_model:
        return [tyre.inflation_pressure]
    low, high = tyre.ranges["pressure"]
    return [low + 0.05 * (high - low), tyre.nominal_pressure, high - 0.05 * (high - low)]


def _assert_close(scalar: float, vector, scale: float) -> None:
    expected = float(vector)
    assert abs(scalar - expected) <= TOLERANCE * max(abs(expected), 1e-6 * scale), (
        scalar,
        expected,
    )


def test_vertical_force_matches(tyre):
    r0 = tyre.unloaded_radius
    for pressure in _pressures(tyre):
        point = tyre.operating_point(pressure)
        for fraction in DEFLECTION_FRACTIONS:
            for rate in RATES_M_PER_S:
                expected = tyre.vertical_force(fraction * r0, rate, pressure=pressure)
                scalar = point.vertical_force(fraction * r0, rate)
                _assert_close(scalar, expected, tyre.nominal_load)


def test_vertical_stiffness_is_the_slope_of_the_vectorised_spring(tyre):
    """Central differences are exact for the quadratic spring (up to round-off ~1e-14)."""
    r0 = tyre.unloaded_radius
    step = 1e-3 * r0
    for pressure in _pressures(tyre):
        point = tyre.operating_point(pressure)
        for fraction in DEFLECTION_FRACTIONS[3:]:
            rho = fraction * r0
            up = tyre.vertical_force(rho + step, pressure=pressure)
            down = tyre.vertical_force(rho - step, pressure=pressure)
            slope = (up - down) / (2.0 * step)
            _assert_close(point.vertical_stiffness(rho), slope, tyre.vertical_stiffness(pressure))


def test_vertical_stiffness_at_the_nominal_load_is_the_tyres(tyre):
    """``Pac2002Tyre.vertical_stiffness`` is the tangent at the load (1 + PFZ1 dpi) FNOMIN."""
    c = tyre.coefficients
    for pressure in _pressures(tyre):
        point = tyre.operating_point(pressure)
        cz = tyre.vertical_stiffness(pressure)
        nominal = cz / c["VERTICAL_STIFFNESS"] * tyre.nominal_load  # (1 + PFZ1 dpi) FNOMIN
        _assert_close(point.vertical_stiffness(point.deflection(nominal)), cz, cz)


def test_deflection_and_loaded_radius_match(tyre):
    for pressure in _pressures(tyre):
        point = tyre.operating_point(pressure)
        for fraction in LOAD_FRACTIONS:
            fz = fraction * tyre.nominal_load
            rho = point.deflection(fz)
            _assert_close(rho, tyre.deflection(fz, pressure), tyre.unloaded_radius)
            standing = tyre.unloaded_radius * tyre.coefficients["Q_RE0"] - rho
            _assert_close(standing, tyre.loaded_radius(fz, pressure), tyre.unloaded_radius)


def test_deflection_inverts_the_spring(tyre):
    """Physics: the static deflection of a load carries that load back (rate 0)."""
    point = tyre.operating_point(_pressures(tyre)[-1])
    for fraction in LOAD_FRACTIONS[4:]:
        fz = fraction * tyre.nominal_load
        _assert_close(point.vertical_force(point.deflection(fz), 0.0), fz, fz)


def test_rolling_radius_matches(tyre):
    for pressure in _pressures(tyre):
        point = tyre.operating_point(pressure)
        for fraction in LOAD_FRACTIONS:
            fz = fraction * tyre.nominal_load
            for omega in SPINS_RAD_PER_S:
                expected = tyre.effective_rolling_radius(fz, omega=omega, pressure=pressure)
                _assert_close(point.rolling_radius(fz, omega), expected, tyre.unloaded_radius)


def test_slip_stiffness_matches_the_evaluated_kxk(tyre):
    for pressure in _pressures(tyre):
        point = tyre.operating_point(pressure)
        for fraction in LOAD_FRACTIONS:
            fz = fraction * tyre.nominal_load
            expected = tyre.evaluate(fz, 0.0, 0.0, 0.0, pressure=pressure).kxk
            _assert_close(point.slip_stiffness(fz), expected, tyre.nominal_load)


def test_the_switched_on_terms_change_the_results(fsae):
    """Guard of the fixture: the modified FSAE tyre really differs where it should."""
    quadratic = _quadratic_fsae(fsae)
    plain, changed = fsae.operating_point(90e3), quadratic.operating_point(90e3)
    fz, rho = fsae.nominal_load, 0.02 * fsae.unloaded_radius
    assert changed.vertical_force(rho, 0.0) != pytest.approx(plain.vertical_force(rho, 0.0))
    assert changed.vertical_stiffness(rho) != pytest.approx(plain.vertical_stiffness(rho))
    assert changed.rolling_radius(fz, 80.0) != pytest.approx(plain.rolling_radius(fz, 80.0))
    assert changed.slip_stiffness(fz) != pytest.approx(plain.slip_stiffness(fz))
