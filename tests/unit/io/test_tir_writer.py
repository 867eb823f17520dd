"""The .tir writer: a written tyre reads back with the same coefficients and forces."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from support import reference_data

from fsae_mbs.errors import InputError
from fsae_mbs.io.tir_writer import tir_text, write_tyre
from fsae_mbs.tyre import Pac2002Tyre

REPO = Path(__file__).resolve().parents[3]
OWN_TIR = REPO / "vehicles" / "fsae_reference" / "tyre" / "fsae_r25b_18x6-10.tir"
MF61 = reference_data("tyre", "MFeval_FSAE_Defaults_MF61.tir")

FZ = np.array([300.0, 1000.0, 2500.0])[:, None, None]
KAPPA = np.linspace(-0.3, 0.3, 7)[None, :, None]
ALPHA = np.radians(np.linspace(-12.0, 12.0, 9))[None, None, :]


def _round_trip(tyre: Pac2002Tyre, tmp_path: Path) -> Pac2002Tyre:
    return Pac2002Tyre.from_tir(write_tyre(tmp_path / "written.tir", tyre, title="round trip"))


def _assert_same_tyre(a: Pac2002Tyre, b: Pac2002Tyre) -> None:
    assert b.coefficients == a.coefficients  # exact: floats are written in full
    assert (b.fittyp, b.tyre_side, b.use_mode, b.has_pressure_model) == (
        a.fittyp,
        a.tyre_side,
        a.use_mode,
        a.has_pressure_model,
    )
    for gamma in (-0.05, 0.0, 0.03):
        fa, fb = a.evaluate(FZ, KAPPA, ALPHA, gamma), b.evaluate(FZ, KAPPA, ALPHA, gamma)
        for name in ("fx", "fy", "mz", "mx", "my"):
            np.testing.assert_array_equal(getattr(fb, name), getattr(fa, name))


def test_reference_tyre_round_trip(tmp_path):
    tyre = Pac2002Tyre.from_tir(OWN_TIR)
    _assert_same_tyre(tyre, _round_trip(tyre, tmp_path))


def test_awkward_floats_and_a_one_sided_tyre_round_trip(tmp_path):
    """Values with 17 significant digits and a LEFT file (mirrored on the right) survive."""
    base = Pac2002Tyre.from_tir(OWN_TIR)
    data = dict(base.coefficients, PDY1=2.0 / 3.0, PHY1=1e-3 / 7.0, PVY1=-0.01 / 3.0)
    tyre = Pac2002Tyre.from_coefficients(data, fittyp=6, tyre_side="LEFT", use_mode=14)
    back = _round_trip(tyre, tmp_path)
    _assert_same_tyre(tyre, back)
    right, back_right = tyre.for_side("right"), back.for_side("right")
    assert back_right.mirrored
    assert back_right.evaluate(1000.0, 0.0, 0.1).fy == right.evaluate(1000.0, 0.0, 0.1).fy


def test_mf61_file_round_trip(tmp_path):
    tyre = Pac2002Tyre.from_tir(MF61)
    _assert_same_tyre(tyre, _round_trip(tyre, tmp_path))


def test_no_pressure_model_stays_without_one(tmp_path):
    """A tyre without NOMPRES is written without it (else the pressure terms would apply)."""
    base = Pac2002Tyre.from_tir(OWN_TIR)
    data = {k: v for k, v in base.coefficients.items() if k not in ("NOMPRES", "INFLPRES")}
    tyre = Pac2002Tyre.from_coefficients(data, use_mode=base.use_mode)
    assert not tyre.has_pressure_model
    back = _round_trip(tyre, tmp_path)
    assert not back.has_pressure_model
    _assert_same_tyre(tyre, back)


def test_blocks_and_infinite_defaults():
    text = tir_text({"UNLOADED_RADIUS": 0.25, "PDY1": 2.5, "FZMAX": float("inf"), "LMUY": 1.0})
    assert "[DIMENSION]" in text and "[LATERAL_COEFFICIENTS]" in text
    assert "[SCALING_COEFFICIENTS]" in text and "FZMAX" not in text


def test_bad_side_is_named():
    with pytest.raises(InputError, match="tyre_side"):
        tir_text({"PDY1": 2.5}, tyre_side="MIDDLE")
