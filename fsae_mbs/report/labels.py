"""Axis labels that read as words: a key or metric name with its unit in brackets.

Names carry their unit in their suffix (``circle_time_s``, ``front.static_camber_deg``,
``lock_delay_s.rl``); a label spells the words and puts the unit in brackets:
``circle time [s]``, ``front static camber [deg]``, ``lock delay rl [s]`` (short words
written out: ``max lateral acceleration [g]``). An objective's label says its goal:
``circle time [s] (minimise)``.
"""

from __future__ import annotations

import re

#: Unit suffixes of key and metric names and how a label writes them, longest first.
UNITS = (
    ("_deg_per_s", "deg/s"), ("_deg_per_g", "deg/g"), ("_rad_per_g", "rad/g"),
    ("_m_per_s2", "m/s^2"), ("_n_per_m", "N/m"), ("_nm_per_deg", "N m/deg"),
    ("_nm_per_rad", "N m/rad"), ("_s_deg", "s deg"), ("_per_s", "1/s"), ("_kph", "km/h"),
    ("_kpa", "kPa"), ("_rpm", "rpm"), ("_deg", "deg"), ("_rad", "rad"), ("_mm", "mm"),
    ("_m2", "m^2"), ("_nm", "N m"), ("_kg", "kg"), ("_m", "m"), ("_s", "s"), ("_g", "g"),
    ("_n", "N"),
)  # fmt: skip
#: Names whose suffix is part of the name, not a unit (the steering ratio tau_s).
NOT_UNITS = frozenset({"tau_s"})
#: Short words of names written out in labels.
WORDS = {
    "lat": "lateral", "long": "longitudinal", "acc": "acceleration", "arb": "anti-roll bar",
    "fz": "Fz", "rms": "RMS", "lltd": "LLTD",
}  # fmt: skip


def quantity_label(name: str) -> str:
    """``"lock_delay_s.rl"`` -> ``"lock delay rl [s]"``; a name without a unit in words."""
    if name in NOT_UNITS:
        return name
    parts = name.split(".")
    for index in range(len(parts) - 1, -1, -1):
        found = _unit_of(parts[index])
        if found is not None:
            stem, unit = found
            words = [*parts[:index], stem, *parts[index + 1 :]]
            return f"{_words(words)} [{unit}]"
    return _words(parts)


def objective_label(objective) -> str:
    """``"circle time [s] (minimise)"``; a target's ``"|circle time - 5.1| [s] (target)"``."""
    label = quantity_label(objective.metric)
    if objective.goal != "target":
        return f"{label} ({objective.goal})"
    words, _, unit = label.partition(" [")
    unit = f" [{unit}" if unit else ""
    return f"|{words} - {objective.target:g}|{unit} (target)"


def _unit_of(part: str) -> tuple[str, str] | None:
    if part in NOT_UNITS:
        return None
    for suffix, unit in UNITS:
        if part.endswith(suffix) and len(part) > len(suffix):
            return part[: -len(suffix)], unit
    return None


def _words(parts: list[str]) -> str:
    words = " ".join(parts).replace("_", " ").split()
    text = " ".join(WORDS.get(word, word) for word in words)
    return re.sub(r"\bk us\b", "K_us", text)  # the understeer gradient keeps its name
