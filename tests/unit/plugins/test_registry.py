"""fsae_mbs.plugins: names come from the installed packages' entry points; an unknown name
lists the registered ones, and a name two packages both register is refused naming both
(the registry never picks one of them silently).

Two small packages are laid out as installed metadata (``*.dist-info``) in a temporary
folder on ``sys.path``, so no pip run is needed."""

from __future__ import annotations

import sys

import pytest

from fsae_mbs import plugins
from fsae_mbs.errors import InputError

GROUP = "fsae_mbs.test_registry"


def _install(folder, package: str, entry_points: str) -> None:
    """A package's metadata with ``entry_points`` (the text of entry_points.txt)."""
    info = folder / f"{package}-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {package}\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(f"[{GROUP}]\n{entry_points}\n")


@pytest.fixture
def registry(tmp_path, monkeypatch):
    _install(tmp_path, "team_a", "hairpin = team_a.hairpin\nslalom = team_a.slalom")
    _install(tmp_path, "team_b", "hairpin = team_b.hairpin")
    monkeypatch.setattr(sys, "path", [str(tmp_path), *sys.path])
    plugins.refresh()
    yield plugins.Registry(GROUP, "event")
    plugins.refresh()


def test_names_are_the_registered_entry_points(registry):
    assert set(registry.names()) == {"hairpin", "slalom"}
    assert "slalom" in registry and "kart" not in registry
    assert registry.entry_point("slalom").value == "team_a.slalom"


def test_an_unknown_name_lists_the_registered_ones_and_the_nearest(registry):
    with pytest.raises(InputError, match=r"unknown event 'slalon'.*hairpin, slalom.*'slalom'"):
        registry.entry_point("slalon", key="event")


def test_a_name_two_packages_register_is_refused_naming_both(registry):
    with pytest.raises(InputError) as refused:
        registry.entry_point("hairpin")
    message = str(refused.value)
    assert "registered twice" in message
    assert "team_a (team_a.hairpin)" in message and "team_b (team_b.hairpin)" in message


def test_one_package_seen_twice_on_the_path_counts_once(tmp_path, monkeypatch):
    for copy in ("site", "editable"):
        (tmp_path / copy).mkdir()
        _install(tmp_path / copy, "team_a", "hairpin = team_a.hairpin")
    monkeypatch.setattr(sys, "path", [str(tmp_path / "site"), str(tmp_path / "editable"),
                                      *sys.path])  # fmt: skip
    plugins.refresh()
    try:
        assert plugins.Registry(GROUP, "event").entry_point("hairpin").value == "team_a.hairpin"
    finally:
        plugins.refresh()


def test_the_names_are_listed_without_refusing_the_doubly_declared_one(registry):
    """Listing reads metadata only: a name declared twice is refused when it is used, so
    the other names (and every command that lists them) still work."""
    declared = registry.declared()
    assert set(declared) == {"hairpin", "slalom"} and declared["slalom"] == "team_a.slalom"
    assert declared["hairpin"] in ("team_a.hairpin", "team_b.hairpin")
