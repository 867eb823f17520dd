"""The CasADi PAC2002 forces against the numpy tyre (the package's reference model).

Both implement the same equations; they must agree to round-off. Checked on a grid of
load, slip ratio, slip angle and camber spanning the operating ranges, combined slip
included, for the reference FSAE tyre (FITTYP 6 + pressure terms), the MF 5.2 truck file
and the MF 6.1 FSAE file of MFeval's example set (``tests/data/tyre``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from support import reference_data

ca = pytest.importorskip("casadi")

from fsae_mbs.tyre.casadi_pac2002 import tyre_force_function  # noqa: E402
from fsae_mbs.tyre.pac2002 import Pac2002Tyre  # noqa: E402

REPO = Path(__file__).resolve().parents[3]
REFERENCE_TIR = REPO / "vehicles" / "fsae_reference" / "tyre" / "fsae_r25b_18x6-10.tir"

RELATIVE_TOLERANCE = 1e-6  # the CasADi and numpy tyres agree to 1e-6 relative


def _grid(tyre):
    fnom = tyre.nominal_load
    fz = np.array([0.02, 0.3, 0.7, 1.0, 1.6, 2.5]) * fnom  # below FZMIN to well above FNOMIN
    kappa = np.array([-0.6, -0.15, -0.04, 0.0, 0.02, 0.1, 0.3])
    alpha = np.radians([-14.0, -6.0, -1.0, 0.0, 0.5, 3.0, 9.0])
    gamma = np.radians([-3.0, 0.0, 2.0])
    return [a.ravel() for a in np.meshgrid(fz, kappa, alpha, gamma, indexing="ij")]


def _compare(tyre, pressure=None, vx=12.0):
    fz, kappa, alpha, gamma = _grid(tyre)
    reference = tyre.evaluate(
        fz=fz, kappa=kappa, alpha=alpha, gamma=gamma, vx=vx, pressure=pressure
    )
    forces = tyre_force_function(tyre, pressure).map(fz.size)
    fx, fy = (np.asarray(v).ravel() for v in forces(fz, kappa, alpha, gamma, np.full(fz.size, vx)))
    for name, mine, theirs in (("fx", fx, reference.fx), ("fy", fy, reference.fy)):
        scale = np.maximum(np.abs(theirs), 1e-3 * tyre.nominal_load)
        worst = float(np.max(np.abs(mine - theirs) / scale))
        assert worst < RELATIVE_TOLERANCE, f"{name}: worst relative error {worst:.2e}"
    return fx, fy


def test_reference_tyre_matches_numpy_tyre_with_road_friction_and_pressure():
    tyre = Pac2002Tyre.from_tir(REFERENCE_TIR).with_road_friction(0.75)
    _compare(tyre)
    _compare(tyre, pressure=95_000.0)  # MF 6.1 pressure terms of the reference file
    fx, _ = _compare(tyre, vx=-3.0)  # rolling backwards: forces change sign as in numpy
    assert np.any(fx != 0.0)


@pytest.mark.parametrize(
    "name", ["MFeval_MagicFormula52_Parameters.tir", "MFeval_FSAE_Defaults_MF61.tir"]
)
def test_mfeval_property_files_match_numpy_tyre(name):
    tyre = Pac2002Tyre.from_tir(reference_data("tyre", name))
    _compare(tyre)
    _compare(tyre.for_side("left"))
    _compare(tyre.for_side("right"))


def test_exact_derivatives_agree_with_finite_differences_of_numpy_tyre():
    """d(Fy)/d(alpha) and d(Fx)/d(kappa) by AD equal central differences of numpy."""
    tyre = Pac2002Tyre.from_tir(REFERENCE_TIR)
    fz, kappa, alpha, gamma, vx = (ca.SX.sym(n) for n in ("fz", "kappa", "alpha", "gamma", "vx"))
    fx, fy = tyre_force_function(tyre)(fz, kappa, alpha, gamma, vx)
    slopes = ca.Function(
        "d", [fz, kappa, alpha, gamma, vx], [ca.jacobian(fy, alpha), ca.jacobian(fx, kappa)]
    )
    point = dict(fz=900.0, kappa=0.03, alpha=0.04, gamma=-0.01, vx=15.0)
    dfy_da, dfx_dk = (float(v) for v in slopes(*point.values()))
    h = 1e-6
    fd_alpha = (
        tyre.evaluate(**{**point, "alpha": point["alpha"] + h}).fy
        - tyre.evaluate(**{**point, "alpha": point["alpha"] - h}).fy
    ) / (2 * h)
    fd_kappa = (
        tyre.evaluate(**{**point, "kappa": point["kappa"] + h}).fx
        - tyre.evaluate(**{**point, "kappa": point["kappa"] - h}).fx
    ) / (2 * h)
    assert dfy_da == pytest.approx(fd_alpha, rel=1e-5)
    assert dfx_dk == pytest.approx(fd_kappa, rel=1e-5)
