"""Read track files: centreline CSV tables and distance/curvature tables.

Two layouts, told apart by their header row (which may itself be a ``#`` comment, as in
the common open minimum-lap-time convention):

- centreline: ``x_m,y_m,w_tr_right_m,w_tr_left_m``, the track widths right and left of
  the centreline; a closed loop unless the file says ``# closed = false``; the last point
  of a closed loop is not repeated;
- distance/curvature: ``s_m,curvature_1_per_m`` with optional ``w_tr_right_m,w_tr_left_m``;
  open unless the file says ``# closed = true``, in which case the last row stands at the
  lap length and closes the loop onto the first row.

Other ``# key = value`` comment lines are directives: ``closed`` (true/false), ``name``
and ``sectors_m`` (comma-separated sector boundaries along the track, m).

Frame: x, y in any fixed ground frame (x east, y north for tests/data/tracks); curvature
positive for a left turn (anticlockwise). Only the numbers are read and checked here
(columns, finite values, row by row); the geometry is checked where the track is built
(:mod:`fsae_mbs.track`).
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fsae_mbs.errors import InputError

CENTRELINE_COLUMNS = ("x_m", "y_m", "w_tr_right_m", "w_tr_left_m")
CURVATURE_COLUMNS = ("s_m", "curvature_1_per_m")
WIDTH_COLUMNS = ("w_tr_right_m", "w_tr_left_m")
DIRECTIVES = ("closed", "name", "sectors_m")
_DIRECTIVE = re.compile(r"^#\s*([A-Za-z_]+)\s*[=:]\s*(.*?)\s*$")


@dataclass(frozen=True)
class TrackTable:
    """The numbers of a track file, as read (no geometry checks yet).

    Attributes
    ----------
    path : Path
        The file.
    layout : str
        ``"centreline"`` or ``"curvature"``.
    columns : dict of str to ndarray
        Each numeric column by its header name, in file order.
    rows : ndarray of int
        The 1-based line number of each data row in the file (for error messages).
    closed : bool
        Whether the track is a closed loop.
    name : str
        The ``name`` directive, or the file stem.
    sectors_m : tuple of float
        Sector boundaries inside the track, m (empty: none declared).
    """

    path: Path
    layout: str
    columns: dict[str, np.ndarray]
    rows: np.ndarray
    closed: bool
    name: str
    sectors_m: tuple[float, ...] = field(default=())

    def row_key(self, index: int) -> str:
        """The ``"row N"`` key of data row ``index`` (0-based), N its line in the file."""
        return f"row {int(self.rows[index])}"


def read_track_table(path: str | Path) -> TrackTable:
    """Read and check the numbers of a track file.

    Parameters
    ----------
    path : path-like
        A centreline or distance/curvature CSV file (see the module doc).

    Raises
    ------
    InputError
        Naming the file and the row for a missing header or column, a wrong number of
        values, a value that is not a finite number, a negative width or an unknown
        directive.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", file=path)
    lines = list(enumerate(path.read_text().splitlines(), start=1))
    header_line, header = _find_header(lines, path)
    layout = "centreline" if "x_m" in header else "curvature"
    required = CENTRELINE_COLUMNS if layout == "centreline" else CURVATURE_COLUMNS
    missing = [name for name in required if name not in header]
    if missing:
        raise InputError(
            f"missing column(s) {', '.join(missing)}; header is {header}",
            file=path,
            key=f"row {header_line}",
        )
    if layout == "curvature" and any(w in header for w in WIDTH_COLUMNS):
        required += tuple(w for w in WIDTH_COLUMNS if w in header)
        if not all(w in header for w in WIDTH_COLUMNS):
            raise InputError(
                "give both w_tr_right_m and w_tr_left_m or neither", file=path, key="header"
            )
    directives = _read_directives(lines, path)
    columns, rows = _read_rows(lines, header_line, header, required, path)
    closed = _parse_bool(directives.get("closed"), layout == "centreline", path)
    sectors = _parse_sectors(directives.get("sectors_m"), path)
    name = directives.get("name") or path.stem
    return TrackTable(path, layout, columns, rows, closed, name, sectors)


def _find_header(lines: list[tuple[int, str]], path: Path) -> tuple[int, list[str]]:
    """The first line (comment or not) that names x_m or s_m as a column."""
    for number, line in lines:
        text = line.strip().lstrip("#").strip()
        if not text or _DIRECTIVE.match(line.strip()):
            continue
        names = [name.strip() for name in next(csv.reader([text]))]
        if "x_m" in names or "s_m" in names:
            return number, names
        if not line.lstrip().startswith("#"):
            break
    raise InputError(
        f"no header row: expected '{','.join(CENTRELINE_COLUMNS)}' "
        f"or '{','.join(CURVATURE_COLUMNS)}'",
        file=path,
    )


def _read_directives(lines: list[tuple[int, str]], path: Path) -> dict[str, str]:
    directives = {}
    for number, line in lines:
        match = _DIRECTIVE.match(line.strip())
        if match is None:
            continue
        key, value = match.group(1).lower(), match.group(2)
        if key not in DIRECTIVES:
            raise InputError(
                f"unknown directive '{key}' (known: {', '.join(DIRECTIVES)})",
                file=path,
                key=f"row {number}",
            )
        directives[key] = value
    return directives


def _read_rows(lines, header_line, header, required, path):
    index = {name: header.index(name) for name in required}
    values = {name: [] for name in required}
    rows = []
    for number, line in lines:
        if number <= header_line or not line.strip() or line.lstrip().startswith("#"):
            continue
        cells = [cell.strip() for cell in next(csv.reader([line]))]
        if len(cells) != len(header):
            raise InputError(
                f"{len(cells)} values for {len(header)} columns", file=path, key=f"row {number}"
            )
        for name, column in index.items():
            values[name].append(_finite(cells[column], name, number, path))
        rows.append(number)
    for name in WIDTH_COLUMNS:
        for number, width in zip(rows, values.get(name, []), strict=False):
            if width < 0.0:
                raise InputError(f"{name} = {width} is negative", file=path, key=f"row {number}")
    return {name: np.array(column) for name, column in values.items()}, np.array(rows, int)


def _finite(text: str, column: str, row: int, path: Path) -> float:
    try:
        value = float(text)
    except ValueError:
        raise InputError(
            f"{column} = '{text}' is not a number", file=path, key=f"row {row}"
        ) from None
    if not math.isfinite(value):
        raise InputError(f"{column} = '{text}' is not a finite number", file=path, key=f"row {row}")
    return value


def _parse_bool(text: str | None, default: bool, path: Path) -> bool:
    if text is None:
        return default
    lowered = text.strip().lower()
    if lowered not in ("true", "false"):
        raise InputError(f"'{text}' is not true or false", file=path, key="closed")
    return lowered == "true"


def _parse_sectors(text: str | None, path: Path) -> tuple[float, ...]:
    if text is None or not text.strip():
        return ()
    try:
        values = tuple(float(item) for item in text.replace(";", ",").split(","))
    except ValueError:
        raise InputError(f"'{text}' is not a list of numbers", file=path, key="sectors_m") from None
    if any(not math.isfinite(v) for v in values) or any(np.diff(values) <= 0.0):
        raise InputError(
            "sector boundaries must be finite and increasing", file=path, key="sectors_m"
        )
    return values
