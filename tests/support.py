"""Paths of the test data: the reference car and the reference data in ``tests/data``."""

from __future__ import annotations

from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
TESTS = REPO / "tests"
REFERENCE_CAR = REPO / "vehicles" / "fsae_reference"
#: External reference data (MFeval tyres, tracks) with their licence notices.
TEST_DATA = TESTS / "data"


def reference_data(*parts: str) -> Path:
    """Path of a file in ``tests/data``; a missing file fails the test (never a skip).

    The data ship with the repository (origins and licences: ``tests/data/README.md``).
    """
    path = TEST_DATA.joinpath(*parts)
    if not path.is_file():
        raise FileNotFoundError(f"test reference data {path} is missing (tests/data/README.md)")
    return path
