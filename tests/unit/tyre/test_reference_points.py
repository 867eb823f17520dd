"""PAC2002 against MFeval 4.3 reference points (``tests/data/tyre``; docs/validation.md).

Source: ``mf52_reference_points.csv``, MFeval 4.3 (validated by its author against TNO
MF-Tyre) on ``MFeval_MagicFormula52_Parameters.tir`` with alpha* = tan(alpha),
gamma* = sin(gamma), Vx = LONGVL, no turn slip; ISO-W axes, angles in degrees. The
issue's tolerances: |dF| <= 1 N and |dM| <= 0.1 N m on every row.
"""

from __future__ import annotations

import csv

import numpy as np
import pytest

FORCE_TOL_N = 1.0
MOMENT_TOL_NM = 0.1
COLUMNS = [  # (ours, csv column, absolute tolerance)
    ("fx", "Fx_N", FORCE_TOL_N),
    ("fy", "Fy_N", FORCE_TOL_N),
    ("mz", "Mz_Nm", MOMENT_TOL_NM),
    ("mx", "Mx_Nm", MOMENT_TOL_NM),
    ("my", "My_Nm", MOMENT_TOL_NM),
    ("sigma_kappa", "sigma_kappa_m", 1e-5),  # CSV printed to ~6 significant digits
    ("sigma_alpha", "sigma_alpha_m", 1e-5),
    ("trail", "trail_m", 1e-6),
    ("kya", "Kya_N_per_rad", 0.5),
    ("kxk", "Kxk_N", 0.5),
]


@pytest.fixture(scope="module")
def rows(reference_csv):
    with reference_csv.open(newline="") as handle:
        return list(csv.DictReader(handle))


def _column(rows, name):
    return np.array([float(row[name]) for row in rows])


def test_csv_covers_pure_combined_camber_and_load(rows):
    assert {row["case"] for row in rows} >= {"pure_long", "pure_lat", "combined", "load_var"}
    assert {float(row["gamma_deg"]) for row in rows} == {0.0, 2.0}


@pytest.mark.parametrize(("ours", "theirs", "tolerance"), COLUMNS)
def test_every_row_matches_mfeval(mf52, rows, ours, theirs, tolerance):
    out = mf52.evaluate(
        fz=_column(rows, "Fz_N"),
        kappa=_column(rows, "kappa"),
        alpha=np.radians(_column(rows, "alpha_deg")),
        gamma=np.radians(_column(rows, "gamma_deg")),
        vx=_column(rows, "Vx_mps"),
    )
    error = np.abs(getattr(out, ours) - _column(rows, theirs))
    worst = int(np.argmax(error))
    assert error[worst] <= tolerance, f"{ours}: {error[worst]:.3g} on row {worst}: {rows[worst]}"


def test_scalar_path_matches_mfeval_too(mf52, rows):
    point = mf52.operating_point()
    for row in rows:
        fx, fy, mz, mx, my = point.forces(
            float(row["Fz_N"]),
            float(row["kappa"]),
            np.radians(float(row["alpha_deg"])),
            np.radians(float(row["gamma_deg"])),
            float(row["Vx_mps"]),
        )
        assert abs(fx - float(row["Fx_N"])) <= FORCE_TOL_N
        assert abs(fy - float(row["Fy_N"])) <= FORCE_TOL_N
        assert abs(mz - float(row["Mz_Nm"])) <= MOMENT_TOL_NM
        assert abs(mx - float(row["Mx_Nm"])) <= MOMENT_TOL_NM
        assert abs(my - float(row["My_Nm"])) <= MOMENT_TOL_NM
