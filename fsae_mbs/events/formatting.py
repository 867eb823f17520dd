"""How the events write their key figures into a table line."""

from __future__ import annotations


def number(value, pattern: str) -> str:
    """``value`` formatted by ``pattern``, or "-" when there is none."""
    return "-" if value is None else pattern.format(value)


def per_item(label: str, values, pattern: str) -> str:
    """``label`` then each ``item value`` of a per-wheel (or per-item) table."""
    if not values:
        return f"{label} -"
    return f"{label} " + " ".join(f"{k} {number(v, pattern)}" for k, v in values.items())
