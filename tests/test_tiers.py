"""The tiers of the suite (tests/conftest.py): every package of fsae_mbs has tests in the
fast tier, and every test file sits in a tier's folder (or here, beside this file, with the
repository's own checks)."""

from __future__ import annotations

import re

from support import REPO, TESTS

PACKAGES = sorted(path.parent.name for path in (REPO / "fsae_mbs").glob("*/__init__.py"))
FAST_FOLDERS = ("unit", "integration")
TIER_FOLDERS = (*FAST_FOLDERS, "slow", "regression")
#: A module-level mark that sends a whole file to the long tier.
WHOLE_FILE_SLOW = re.compile(r"^pytestmark = pytest\.mark\.slow", re.MULTILINE)


def fast_test_files(package: str) -> list[str]:
    """Test files of ``package`` in the fast folders that are not wholly marked slow."""
    files = []
    for tier in FAST_FOLDERS:
        for path in sorted((TESTS / tier / package).glob("test_*.py")):
            if not WHOLE_FILE_SLOW.search(path.read_text()):
                files.append(path.relative_to(TESTS).as_posix())
    return files


def test_every_package_has_tests_in_the_fast_tier():
    assert len(PACKAGES) >= 12  # cli, drivers, events, io, ..., vehicle
    missing = [package for package in PACKAGES if not fast_test_files(package)]
    assert not missing, f"no fast tests in tests/unit/<package> or tests/integration/: {missing}"


def test_every_test_file_sits_in_a_tier_folder():
    misplaced = [
        path.relative_to(TESTS).as_posix()
        for path in TESTS.rglob("test_*.py")
        if path.parent != TESTS and path.relative_to(TESTS).parts[0] not in TIER_FOLDERS
    ]
    assert not misplaced, f"test files outside {TIER_FOLDERS}: {misplaced}"
