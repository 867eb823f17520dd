"""Shared test fixtures and the tiers of the suite.

Tiers (``[tool.pytest.ini_options]`` in pyproject.toml runs the fast one by default):

- ``tests/unit/<package>``: one package, no solver;
- ``tests/integration/<package>``: several layers together, short model runs;
- ``tests/slow`` and ``tests/regression``: the long tier, every test marked ``slow`` here
  by its path (``python -m pytest -q -m slow``).

Fixtures: the reference car with its baseline set-up, a writable copy of its folder, and
the package's disk caches (tyre tables, compiled functions) in a temporary folder of the
session, so that no test reads what an earlier run or another test session left behind.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import pytest
from support import REFERENCE_CAR, TESTS

from fsae_mbs._cache import CACHE_ENV

#: Fixtures shared across folders (a conftest's fixtures reach only its own folder).
pytest_plugins = ["tyre_fixtures"]

#: Folders whose every test belongs to the long tier.
SLOW_FOLDERS = (TESTS / "slow", TESTS / "regression")


def pytest_ignore_collect(collection_path: Path, config) -> bool | None:
    """With the default ``-m "not slow"`` the slow folders are not even imported."""
    default = " ".join(config.option.markexpr.split()) == "not slow"
    if default and any(collection_path.resolve() == folder for folder in SLOW_FOLDERS):
        return True
    return None


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(items):
    """Mark every test under :data:`SLOW_FOLDERS` ``slow`` (before ``-m`` selects), and
    group it with its file's tests on one xdist worker (their module fixtures are long)."""
    for item in items:
        path = item.path.resolve()
        if any(path.is_relative_to(folder) for folder in SLOW_FOLDERS):
            item.add_marker(pytest.mark.slow)
            item.add_marker(pytest.mark.xdist_group(path.relative_to(TESTS).as_posix()))


@pytest.fixture(scope="session", autouse=True)
def package_cache(tmp_path_factory) -> Path:
    """The package's cache folder (``$FSAE_MBS_CACHE``) for this session: empty at the
    start, shared by the xdist workers of one run (the package writes it atomically) and
    by the commands the tests start (they inherit the environment)."""
    root = tmp_path_factory.getbasetemp()
    if os.environ.get("PYTEST_XDIST_WORKER"):
        root = root.parent  # the run's folder, above each worker's own
    folder = root / "fsae_mbs_cache"
    folder.mkdir(exist_ok=True)
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv(CACHE_ENV, str(folder))
        yield folder


@pytest.fixture
def car_copy(tmp_path: Path) -> Path:
    """A writable copy of the reference vehicle folder."""
    target = tmp_path / "car"
    shutil.copytree(REFERENCE_CAR, target)
    return target


@pytest.fixture(scope="session")
def reference_vehicle():
    """The reference car with its baseline set-up."""
    from fsae_mbs import load_vehicle

    return load_vehicle(REFERENCE_CAR)
