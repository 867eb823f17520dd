"""The simplified load-interpolated Pacejka tyre (the Formula One car's tyre): its peaks sit
where the parameters put them, it interpolates in load, it follows the slip direction in
combined slip, and the numpy and CasADi paths agree.

Parameters: the Perantoni & Limebeer (2014) tyre as the open fastest-lap project publishes
it (vehicles/f1_limebeer2014/vehicle.toml)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fsae_mbs.errors import InputError
from fsae_mbs.tyre.simple_pacejka import SimplePacejkaTyre

F1_TYRE = dict(
    radius_m=0.33, fz1_n=2000.0, fz2_n=6000.0, mu_x1=1.75, mu_x2=1.40, mu_y1=1.80, mu_y2=1.45,
    kappa_max1=0.11, kappa_max2=0.10, alpha_max1_deg=9.0, alpha_max2_deg=8.0,
    shape_x=1.9, shape_y=1.9,
)  # fmt: skip


@pytest.fixture(scope="module")
def tyre():
    return SimplePacejkaTyre(**F1_TYRE)


@pytest.mark.parametrize(("fz", "mu_x", "mu_y", "kappa", "alpha_deg"),
                         [(2000.0, 1.75, 1.80, 0.11, 9.0), (6000.0, 1.40, 1.45, 0.10, 8.0),
                          (4000.0, 1.575, 1.625, 0.105, 8.5)])  # fmt: skip
def test_pure_slip_peaks_where_the_parameters_say(tyre, fz, mu_x, mu_y, kappa, alpha_deg):
    """At the reference loads (and linearly between them) the pure-slip curves reach mu Fz,
    at tan(pi / 2Q) / S of the normalising slips (0.751 for Q = 1.9, worked by hand from
    mu sin(Q atan(S rho)) = mu at Q atan(S rho) = pi / 2)."""
    share = SimplePacejkaTyre.peak_slip_fraction(1.9)
    assert share == pytest.approx(0.7512, abs=1e-4)
    kappas = np.linspace(0.0, 0.4, 40001)
    fx = tyre.evaluate(fz, kappa=kappas).fx
    assert kappas[np.argmax(fx)] == pytest.approx(share * kappa, abs=1e-4)
    assert fx.max() == pytest.approx(mu_x * fz, rel=1e-7)
    alphas = np.radians(np.linspace(0.0, 30.0, 30001))
    fy = tyre.evaluate(fz, alpha=alphas).fy
    assert math.degrees(alphas[np.argmin(fy)]) == pytest.approx(share * alpha_deg, abs=2e-3)
    assert -fy.min() == pytest.approx(mu_y * fz, rel=1e-7)


def test_iso_signs_and_symmetry(tyre):
    """ISO-W: Fy < 0 for alpha > 0, Fx > 0 driving; odd in each slip."""
    out = tyre.evaluate(3000.0, kappa=0.05, alpha=0.05)
    assert out.fx > 0 and out.fy < 0
    mirrored = tyre.evaluate(3000.0, kappa=-0.05, alpha=-0.05)
    assert mirrored.fx == pytest.approx(-out.fx) and mirrored.fy == pytest.approx(-out.fy)


def test_combined_slip_follows_the_slip_direction_inside_the_ellipse(tyre):
    """The force points along the normalised slip and never leaves the friction ellipse."""
    fz = 4000.0
    kappa, alpha = np.meshgrid(np.linspace(-0.3, 0.3, 61), np.radians(np.linspace(-20, 20, 81)))
    out = tyre.evaluate(fz, kappa=kappa, alpha=alpha)
    peak = tyre.peaks(fz)
    ellipse = (out.fx / (peak.mu_x * fz)) ** 2 + (out.fy / (peak.mu_y * fz)) ** 2
    assert ellipse.max() <= 1.0 + 1e-9
    # fx / mu_x : fy / mu_y = kappa_n : alpha_n (cross-multiplied: no division by zero)
    kappa_n, alpha_n = kappa / peak.kappa_max, alpha / peak.alpha_max
    np.testing.assert_allclose(out.fx / peak.mu_x * alpha_n, -out.fy / peak.mu_y * kappa_n,
                               atol=1e-9)  # fmt: skip


def test_road_friction_scales_the_peaks(tyre):
    wet = tyre.with_road_friction(0.75)
    kappa = SimplePacejkaTyre.peak_slip_fraction(1.9) * 0.11
    assert wet.evaluate(2000.0, kappa=kappa).fx == pytest.approx(0.75 * 1.75 * 2000.0)


def test_casadi_expressions_equal_numpy(tyre):
    ca = pytest.importorskip("casadi")
    fz, kappa, alpha = (ca.SX.sym(n) for n in ("fz", "kappa", "alpha"))
    function = ca.Function("f", [fz, kappa, alpha], list(tyre.casadi_forces(fz, kappa, alpha)))
    for point in [(2500.0, 0.03, -0.1), (5500.0, -0.2, 0.02), (1000.0, 0.0, 0.0)]:
        fx, fy = (float(v) for v in function(*point))
        out = tyre.evaluate(*point[:1], kappa=point[1], alpha=point[2])
        assert fx == pytest.approx(float(out.fx), abs=1e-9)
        assert fy == pytest.approx(float(out.fy), abs=1e-9)


def test_bad_parameters_are_refused_by_name():
    with pytest.raises(InputError, match="fz1_n"):
        SimplePacejkaTyre(**{**F1_TYRE, "fz1_n": 7000.0})
    with pytest.raises(InputError, match="shape_x"):
        SimplePacejkaTyre(**{**F1_TYRE, "shape_x": 0.9})
    with pytest.raises(InputError, match="mu_y1"):
        SimplePacejkaTyre.from_dict({**F1_TYRE, "mu_y1": -1.0}, file="tyre.toml")
    with pytest.raises(InputError, match="unknown key"):
        SimplePacejkaTyre.from_dict({**F1_TYRE, "mu_z": 1.0}, file="tyre.toml")
