"""Refactoring guard: the quick events, three quasi-static laps and the optimal-control lap
on FSG give the figures recorded in ``reference_results.json`` (by ``record.py``), to the
last digit. A deliberate change of results re-records the file and says so in its commit."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from regression.record import collect

REFERENCE = json.loads((Path(__file__).parent / "reference_results.json").read_text())


def differences(expected, actual, path="") -> list[str]:
    """Every place where ``actual`` differs from ``expected`` (relative 1e-12 on numbers)."""
    if isinstance(expected, dict):
        missing = [f"{path}.{k}: missing" for k in expected if k not in actual]
        common = [k for k in expected if k in actual]
        return missing + [
            d for k in common for d in differences(expected[k], actual[k], f"{path}.{k}")
        ]
    if isinstance(expected, list):
        if len(expected) != len(actual):
            return [f"{path}: {len(actual)} items, expected {len(expected)}"]
        return [
            d
            for i, (e, a) in enumerate(zip(expected, actual, strict=True))
            for d in differences(e, a, f"{path}[{i}]")
        ]
    if isinstance(expected, float) and isinstance(actual, float):
        same = math.isclose(expected, actual, rel_tol=1e-12, abs_tol=1e-12)
        return [] if same else [f"{path}: {actual!r}, expected {expected!r}"]
    return [] if expected == actual else [f"{path}: {actual!r}, expected {expected!r}"]


@pytest.mark.slow
@pytest.mark.parametrize("part", ["events", "laps", "ocp"])
def test_results_unchanged(part):
    found = differences(REFERENCE[part], collect((part,))[part])
    assert not found, "\n".join(found[:30])
