"""The tyre tables of the lap model are reused across set-ups, in memory and on disk, and
give the same numbers as a fresh build."""

from __future__ import annotations

from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest

from fsae_mbs import load_vehicle
from fsae_mbs._cache import CACHE_ENV
from fsae_mbs.lapsim import tyre_limits
from fsae_mbs.lapsim.tyre_limits import TyreLimits, cached_tyre_limits, tyre_fingerprint
from fsae_mbs.tyre import Pac2002Tyre

REPO = Path(__file__).resolve().parents[3]
MAX_LOAD_N = 3500.0


@pytest.fixture()
def tyre():
    return Pac2002Tyre.from_tir(load_vehicle(REPO / "vehicles" / "fsae_reference").tyre_file)


@pytest.fixture()
def fresh_cache(monkeypatch, tmp_path):
    """An empty memory cache and a disk cache in a temporary folder."""
    monkeypatch.setattr(tyre_limits, "_CACHE", type(tyre_limits._CACHE)())
    monkeypatch.setenv(CACHE_ENV, str(tmp_path))
    return tmp_path


def same_tables(a: TyreLimits, b: TyreLimits) -> bool:
    return all(np.array_equal(getattr(a, f.name), getattr(b, f.name)) for f in fields(TyreLimits))


def test_equal_tyres_share_their_tables(tyre, fresh_cache):
    """A tyre read again (a new object, the same coefficients) finds the tables; another
    pressure or another road does not."""
    first = cached_tyre_limits(tyre, 70e3, MAX_LOAD_N)
    again = Pac2002Tyre.from_tir(tyre.source)
    assert tyre_fingerprint(again) == tyre_fingerprint(tyre)
    assert cached_tyre_limits(again, 70e3, MAX_LOAD_N) is first
    assert cached_tyre_limits(tyre, 80e3, MAX_LOAD_N) is not first
    wet = tyre.with_road_friction(0.75)
    assert tyre_fingerprint(wet) != tyre_fingerprint(tyre)
    assert cached_tyre_limits(wet, 70e3, MAX_LOAD_N) is not first
    with pytest.raises(ValueError):
        first.fy_peak_positive[0, 0] = 1.0  # shared tables are read-only


def test_tables_on_disk_are_the_built_ones(tyre, fresh_cache, monkeypatch):
    """A new process (here: an emptied memory cache) reads the stored tables: the same
    numbers, to the bit, as a fresh build."""
    built = TyreLimits.build(tyre, 70e3, MAX_LOAD_N)
    cached_tyre_limits(tyre, 70e3, MAX_LOAD_N)
    assert len(list(fresh_cache.glob("*.npz"))) == 1
    monkeypatch.setattr(tyre_limits, "_CACHE", type(tyre_limits._CACHE)())
    monkeypatch.setattr(TyreLimits, "build", None)  # a rebuild would fail
    assert same_tables(cached_tyre_limits(tyre, 70e3, MAX_LOAD_N), built)


def test_disk_cache_can_be_switched_off(tyre, fresh_cache, monkeypatch):
    monkeypatch.setenv(CACHE_ENV, "off")
    cached_tyre_limits(tyre, 70e3, MAX_LOAD_N)
    assert not list(fresh_cache.glob("*.npz"))


def test_other_tyre_kinds_are_built_each_time(tyre, fresh_cache):
    """A tyre without a fingerprint (any object with ``evaluate``) is never shared."""

    class Wrapped:
        def evaluate(self, **kwargs):
            return tyre.evaluate(**kwargs)

    wrapped = Wrapped()
    assert tyre_fingerprint(wrapped) is None
    first = cached_tyre_limits(wrapped, 70e3, MAX_LOAD_N)
    assert cached_tyre_limits(wrapped, 70e3, MAX_LOAD_N) is not first
    assert same_tables(first, TyreLimits.build(tyre, 70e3, MAX_LOAD_N))
