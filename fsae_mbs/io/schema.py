"""One checker for every hand-edited TOML file: a typed, validated view of a table.

Vehicle files, set-ups, event files and study files are all read through :class:`Table`.
Each getter returns a plain Python value of the asked-for type or raises one
:class:`~fsae_mbs.errors.InputError` that names the file, the dotted key (``front.
spring_rate_n_per_m``, ``mini_events[0].end[1].test``) and the problem. No unit
conversion happens here: key names carry their units, and the reader multiplies.

Typical use::

    data = Table.read(path)                        # file -> Table (or Table(dict, path))
    data.known("schema_version", "name", "front")  # refuse typos (and wrong units in keys)
    if data.integer("schema_version", default=1) != 1:
        data.fail("schema_version", "only schema_version = 1 is understood")
    front = data.table("front")                    # sub-table; its keys read "front.<key>"
    rate = front.positive("spring_rate_n_per_m")
    camber = math.radians(front.number("static_camber_deg", -6.0, 3.0))
    for case in data.tables("cases", default=[]):  # [[cases]]: keys read "cases[i].<key>"
        case.string("kind", choices=("oat", "grid"))

Getters
-------
``number`` (optional closed range), ``positive``, ``non_negative``, ``fraction`` (0-1),
``integer``, ``string`` (optional choices), ``boolean``, ``numbers`` (a list, optional
length), ``file_path`` (relative to a folder, must exist), ``parsed`` (a value turned into
something by a function that raises ValueError), ``table`` / ``tables`` (sub-tables) and
``known`` (no other keys). Every getter but ``numbers``, ``file_path`` and the table ones
takes ``default``: returned when the key is absent (without checking it). A missing key
without a default is an error.

Numbers written as text (``"vehicle.powertrain.launch_speed_rpm"``) can be allowed by
giving the root table a ``reference`` function: it receives the text and returns the value
(or raises ValueError saying why not); sub-tables inherit it.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any, NoReturn

from fsae_mbs.errors import InputError, did_you_mean

#: Marks "no default given" (None is a valid default for some readers).
REQUIRED: Any = object()


def read_toml(path: str | Path) -> dict:
    """Parse a TOML file, or raise InputError naming the file and the syntax error."""
    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", file=path)
    try:
        return tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as error:
        raise InputError(f"not valid TOML: {error}", file=path) from None


def _is_number(value) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


class Table:
    """A typed, validated view of one TOML table.

    Parameters
    ----------
    data : mapping
        The table as parsed (``tomllib`` output or any dict).
    file : path-like or str, optional
        Named in every error (a label such as ``"<set-up values>"`` will do).
    prefix : str
        Dotted name of this table followed by ``"."`` (``"front."``); "" for the file root.
    reference : callable, optional
        ``reference(text) -> value`` resolves numbers given as text; None refuses them.

    Attributes
    ----------
    data : dict
        The raw table (read-only by convention).
    file : Path or None
    prefix : str
    """

    def __init__(
        self,
        data: Mapping,
        file: str | Path | None = None,
        prefix: str = "",
        reference: Callable[[str], object] | None = None,
    ):
        self.data, self.prefix, self.reference = data, prefix, reference
        self.file = None if file is None else Path(file)

    @classmethod
    def read(cls, path: str | Path, reference: Callable[[str], object] | None = None) -> Table:
        """The root table of a TOML file (:func:`read_toml`)."""
        return cls(read_toml(path), path, reference=reference)

    # -- names and errors ----------------------------------------------------------------
    @property
    def name(self) -> str:
        """Dotted name of this table ("" for the file root)."""
        return self.prefix.removesuffix(".")

    def dotted(self, key: str) -> str:
        """The dotted name of ``key`` in this table ("" names the table itself)."""
        return self.prefix + key if key else self.name

    def fail(self, key: str, problem: str) -> NoReturn:
        """Raise the InputError of ``key`` ("" for the table itself) in this file."""
        raise InputError(problem, file=self.file, key=self.dotted(key) or None)

    def has(self, key: str) -> bool:
        """True when ``key`` is present."""
        return key in self.data

    def __contains__(self, key: str) -> bool:
        return key in self.data

    def keys(self) -> list[str]:
        """The keys present, in file order."""
        return list(self.data)

    def _absent(self, key: str, default) -> bool:
        """True when ``key`` is absent and a default stands in for it."""
        return default is not REQUIRED and key not in self.data

    def value(self, key: str, default=REQUIRED):
        """The raw value of ``key`` (``default`` when absent; missing without one: error)."""
        if key not in self.data:
            if default is REQUIRED:
                self.fail(key, "missing key")
            return default
        return self.data[key]

    # -- structure -----------------------------------------------------------------------
    def known(self, *keys: str) -> None:
        """Refuse keys not in ``keys`` (catches typos and wrong units in key names)."""
        for key in self.data:
            if key not in keys:
                hint = did_you_mean(key, keys)
                self.fail(key, f"unknown key{hint} (expected one of: {', '.join(keys)})")

    def table(self, key: str, optional: bool = False) -> Table:
        """The sub-table ``key``; with ``optional``, an empty one where it is absent."""
        if optional and key not in self.data:
            return self._child({}, f"{self.prefix}{key}.")
        if key not in self.data:
            self.fail(key, f"missing table [{self.dotted(key)}]")
        value = self.data[key]
        if not isinstance(value, Mapping):
            self.fail(key, "must be a table")
        return self._child(value, f"{self.prefix}{key}.")

    def tables(self, key: str, default=REQUIRED) -> list[Table]:
        """The array of tables ``key`` (``[[key]]``), each named ``key[i]``."""
        if self._absent(key, default):
            return default
        values = self.value(key)
        if not isinstance(values, list):
            self.fail(key, f"must be a list of tables ([[{self.dotted(key)}]])")
        for index, value in enumerate(values):
            if not isinstance(value, Mapping):
                self.fail(f"{key}[{index}]", "must be a table")
        return [
            self._child(value, f"{self.prefix}{key}[{index}].")
            for index, value in enumerate(values)
        ]

    def _child(self, data: Mapping, prefix: str) -> Table:
        return Table(data, self.file, prefix, self.reference)

    # -- values --------------------------------------------------------------------------
    def number(
        self, key: str, low: float = -math.inf, high: float = math.inf, default=REQUIRED
    ) -> float:
        """A finite number in the closed range [``low``, ``high``], as float."""
        if self._absent(key, default):
            return default if default is None else float(default)
        value = self.value(key)
        if isinstance(value, str) and self.reference is not None:
            try:
                value = self.reference(value)
            except ValueError as error:
                self.fail(key, str(error))
        if not _is_number(value):
            self.fail(key, f"{value!r} is not a number")
        if not math.isfinite(value):
            self.fail(key, f"{value} is not a finite number")
        if not low <= value <= high:
            self.fail(key, f"{value} is outside the allowed range [{low}, {high}]")
        return float(value)

    def positive(self, key: str, default=REQUIRED) -> float:
        """A finite number > 0."""
        if self._absent(key, default):
            return default
        value = self.number(key)
        if value <= 0.0:
            self.fail(key, f"{value} must be positive")
        return value

    def non_negative(self, key: str, default=REQUIRED) -> float:
        """A finite number >= 0."""
        if self._absent(key, default):
            return default
        value = self.number(key)
        if value < 0.0:
            self.fail(key, f"{value} must not be negative")
        return value

    def fraction(self, key: str, default=REQUIRED) -> float:
        """A number in [0, 1]."""
        return self.number(key, 0.0, 1.0, default=default)

    def integer(
        self, key: str, low: int | None = None, high: int | None = None, default=REQUIRED
    ) -> int:
        """An integer (not a float, not a boolean), optionally within [``low``, ``high``]."""
        if self._absent(key, default):
            return default
        value = self.value(key)
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(key, f"{value!r} is not an integer")
        if (low is not None and value < low) or (high is not None and value > high):
            self.fail(key, f"{value} is outside the allowed range [{low}, {high}]")
        return value

    def string(self, key: str, default=REQUIRED, choices: Iterable[str] = ()) -> str:
        """A string, one of ``choices`` when given."""
        if self._absent(key, default):
            return default
        value = self.value(key)
        if not isinstance(value, str):
            self.fail(key, f"{value!r} is not a string")
        choices = tuple(choices)
        if choices and value not in choices:
            hint = did_you_mean(value, choices)
            self.fail(key, f"'{value}' is not one of {', '.join(choices)}{hint}")
        return value

    def boolean(self, key: str, default=REQUIRED) -> bool:
        """``true`` or ``false``."""
        if self._absent(key, default):
            return default
        value = self.value(key)
        if not isinstance(value, bool):
            self.fail(key, f"{value!r} is not true or false")
        return value

    def numbers(self, key: str, length: int | None = None, positive: bool = False) -> list[float]:
        """A list of finite numbers (of ``length`` when given; each > 0 with ``positive``)."""
        values = self.value(key)
        if not isinstance(values, list) or (length is not None and len(values) != length):
            self.fail(key, f"must be a list of {length or 'some'} numbers")
        for value in values:
            if not _is_number(value):
                self.fail(key, f"{value!r} is not a number")
            if not math.isfinite(value) or (positive and value <= 0.0):
                self.fail(key, f"{value} must be {'positive' if positive else 'finite'}")
        return [float(value) for value in values]

    def file_path(self, key: str, folder: str | Path) -> Path:
        """A file named relative to ``folder``; it must exist."""
        path = Path(folder) / self.string(key)
        if not path.is_file():
            self.fail(key, f"file not found: {path}")
        return path

    def parsed(self, key: str, parse: Callable[[Any], Any], default=REQUIRED):
        """``parse(value)``; its ValueError becomes the InputError of ``key``."""
        if self._absent(key, default):
            return default
        value = self.value(key)
        try:
            return parse(value)
        except ValueError as error:
            self.fail(key, str(error))


__all__ = ["REQUIRED", "Table", "read_toml"]
