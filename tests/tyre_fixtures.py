"""Fixtures of the tyre tests (unit and integration): the reference data and the package's
own tyre. A plugin of tests/conftest.py, so every folder sees them."""

from __future__ import annotations

from pathlib import Path

import pytest
from support import REFERENCE_CAR, reference_data

from fsae_mbs.tyre import Pac2002Tyre

OWN_TIR = REFERENCE_CAR / "tyre" / "fsae_r25b_18x6-10.tir"


@pytest.fixture(scope="session")
def mf52_path() -> Path:
    return reference_data("tyre", "MFeval_MagicFormula52_Parameters.tir")


@pytest.fixture(scope="session")
def mf52(mf52_path) -> Pac2002Tyre:
    """The MFeval MF 5.2 truck tyre (FNOMIN 9416.6 N)."""
    return Pac2002Tyre.from_tir(mf52_path)


@pytest.fixture(scope="session")
def mf61() -> Pac2002Tyre:
    """The MFeval MF 6.1 FSAE-size tyre with pressure terms (TYRESIDE Left)."""
    return Pac2002Tyre.from_tir(reference_data("tyre", "MFeval_FSAE_Defaults_MF61.tir"))


@pytest.fixture(scope="session")
def reference_csv() -> Path:
    return reference_data("tyre", "mf52_reference_points.csv")


@pytest.fixture(scope="session")
def fsae() -> Pac2002Tyre:
    """The package's own reference FSAE tyre."""
    return Pac2002Tyre.from_tir(OWN_TIR)
