"""The documentation site builds: ``mkdocs build --strict`` passes (mkdocs.yml, docs/).

Strict mode fails on a broken link or anchor, a page left out of the navigation and a
docstring warning of the API pages, so this test keeps all of them true. It needs the
``docs`` extra (``pip install ".[docs]"``) and skips without it.
"""

from __future__ import annotations

import html
import os
import re
import subprocess
import sys

import pytest
from support import REPO

pytestmark = pytest.mark.slow


def _summary_words(function) -> str:
    """The plain words that open a docstring's first line (before any markup)."""
    first_line = function.__doc__.strip().splitlines()[0]
    return re.split(r"[`:*(]", first_line)[0].strip()


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    pytest.importorskip("mkdocs", reason="mkdocs is not installed (pip install '.[docs]')")
    pytest.importorskip("mkdocstrings_handlers.python", reason="mkdocstrings-python missing")
    pytest.importorskip("material", reason="mkdocs-material is not installed")
    site_dir = tmp_path_factory.mktemp("site")
    build = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(site_dir)],
        cwd=REPO,
        capture_output=True,
        text=True,
        env={**os.environ, "NO_MKDOCS_2_WARNING": "1"},
    )
    assert build.returncode == 0, f"mkdocs build --strict failed:\n{build.stderr}"
    return site_dir


def test_site_has_the_home_and_getting_started_pages(site):
    assert (site / "index.html").is_file()
    page = (site / "getting_started.html").read_text()
    assert "fsae-mbs events vehicles/fsae_reference" in html.unescape(page)
    for image in re.findall(r'<img[^>]+src="([^"]+)"', page):
        assert (site / image).is_file(), image


def test_api_pages_render_the_docstrings(site):
    import fsae_mbs

    vehicle = (site / "api" / "vehicle.html").read_text()
    assert 'id="fsae_mbs.load_vehicle"' in vehicle
    assert _summary_words(fsae_mbs.load_vehicle) in html.unescape(vehicle)
    results = (site / "api" / "results.html").read_text()
    assert _summary_words(fsae_mbs.Outcome) in html.unescape(results)
    for page in (site / "api").rglob("*.html"):
        text = page.read_text()
        assert "::: fsae_mbs" not in text, f"{page}: an API directive was not rendered"
        assert ":class:`" not in text, f"{page}: a Sphinx role was left raw"
