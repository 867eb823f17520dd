"""Writer of PAC2002 / Magic Formula tyre property files (Adams TeimOrbit ``.tir``).

The counterpart of :mod:`fsae_mbs.tyre.coefficients`: it writes a coefficient
dictionary in SI units (``[UNITS]`` meter, newton, radians, kg, second; pressures
therefore in Pa) so that ``Pac2002Tyre.from_tir`` reads back the same numbers.
Floats are written with the shortest text that reads back to the same float, so a
write / read round trip is exact; round the values first for a tidier file.

Each key goes to the block the Adams and MF-Tyre files use for it (``[DIMENSION]``,
``[VERTICAL]``, ``[LATERAL_COEFFICIENTS]``, ...); keys of no known block go to
``[MODEL]``. The reader takes keys from any block, so the layout is for people only.
Infinite values (the reader's defaults for an absent range) are not written.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from pathlib import Path

from fsae_mbs.errors import InputError

_UNITS = {"LENGTH": "meter", "FORCE": "newton", "ANGLE": "radians", "MASS": "kg", "TIME": "second"}

#: Blocks with their keys listed explicitly, in file order.
_LISTED_BLOCKS = {
    "MODEL": ("USE_MODE", "VXLOW", "LONGVL"),
    "DIMENSION": ("UNLOADED_RADIUS", "WIDTH", "ASPECT_RATIO", "RIM_RADIUS", "RIM_WIDTH"),
    "OPERATING_CONDITIONS": ("INFLPRES", "NOMPRES"),
    "INERTIA": ("MASS", "IXX", "IYY", "BELT_MASS", "BELT_IXX", "BELT_IYY", "GRAVITY"),
    "VERTICAL": (
        "FNOMIN",
        "VERTICAL_STIFFNESS",
        "VERTICAL_DAMPING",
        "PFZ1",
        "MC_CONTOUR_A",
        "MC_CONTOUR_B",
        "BREFF",
        "DREFF",
        "FREFF",
        "Q_RE0",
        "Q_V1",
        "Q_V2",
        "Q_FZ2",
        "Q_FCX",
        "Q_FCY",
        "Q_CAM",
        "BOTTOM_OFFST",
        "BOTTOM_STIFF",
    ),
    "STRUCTURAL": (
        "LONGITUDINAL_STIFFNESS",
        "LATERAL_STIFFNESS",
        "YAW_STIFFNESS",
        "PCFX1",
        "PCFX2",
        "PCFX3",
        "PCFY1",
        "PCFY2",
        "PCFY3",
    ),
    "LONG_SLIP_RANGE": ("KPUMIN", "KPUMAX"),
    "SLIP_ANGLE_RANGE": ("ALPMIN", "ALPMAX"),
    "INCLINATION_ANGLE_RANGE": ("CAMMIN", "CAMMAX"),
    "VERTICAL_FORCE_RANGE": ("FZMIN", "FZMAX"),
    "INFLATION_PRESSURE_RANGE": ("PRESMIN", "PRESMAX"),
}

#: Coefficient blocks by key pattern (after the listed blocks), in file order.
_PATTERN_BLOCKS = (
    ("SCALING_COEFFICIENTS", re.compile(r"^L[A-Z]+$")),
    ("LONGITUDINAL_COEFFICIENTS", re.compile(r"^[PR][A-Z]X\d+$")),
    ("OVERTURNING_COEFFICIENTS", re.compile(r"^(QSX\d+|PPMX\d+)$")),
    ("LATERAL_COEFFICIENTS", re.compile(r"^[PR][A-Z]Y\d+$")),
    ("ROLLING_COEFFICIENTS", re.compile(r"^QSY\d+$")),
    ("ALIGNING_COEFFICIENTS", re.compile(r"^(Q[A-Z]Z\d+|SSZ\d+|PPZ\d+|MBELT)$")),
)

_BLOCK_ORDER = (
    "MODEL",
    "DIMENSION",
    "OPERATING_CONDITIONS",
    "INERTIA",
    "VERTICAL",
    "STRUCTURAL",
    "LONG_SLIP_RANGE",
    "SLIP_ANGLE_RANGE",
    "INCLINATION_ANGLE_RANGE",
    "VERTICAL_FORCE_RANGE",
    "INFLATION_PRESSURE_RANGE",
    *(name for name, _ in _PATTERN_BLOCKS),
)

_FITTYP_NOTES = {6: "Magic Formula 5.2 (PAC2002)", 21: "Magic Formula 5.2", 61: "Magic Formula 6.1"}
_SIDES = ("LEFT", "RIGHT", "SYMMETRIC")
_NATURAL = re.compile(r"(\d+)")


def format_value(value: float | int | str) -> str:
    """A value as TeimOrbit text: strings quoted, ints bare, floats exact (shortest repr)."""
    if isinstance(value, str):
        return f"'{value}'"
    if isinstance(value, bool):
        raise InputError(f"a .tir value cannot be a bool: {value!r}")
    if isinstance(value, int):
        return str(value)
    return repr(float(value))


def _line(key: str, value: float | int | str, comment: str = "") -> str:
    text = f"{key:<25}= {format_value(value):<22}"
    return f"{text}$ {comment}" if comment else text.rstrip()


def _block_of(key: str) -> str:
    for block, keys in _LISTED_BLOCKS.items():
        if key in keys:
            return block
    for block, pattern in _PATTERN_BLOCKS:
        if pattern.match(key):
            return block
    return "MODEL"


def _sort_key(block: str, key: str) -> tuple:
    listed = _LISTED_BLOCKS.get(block, ())
    if key in listed:
        return (0, listed.index(key))
    # coefficient names: letters then number (PCX1, PDX1, PDX2, ..., PKX10)
    return (1, *(int(p) if p.isdigit() else p for p in _NATURAL.split(key)))


def tir_text(
    coefficients: Mapping[str, float],
    *,
    fittyp: int = 6,
    tyre_side: str = "SYMMETRIC",
    use_mode: int = 4,
    pressure_model: bool = True,
    title: str = "",
    comments: Mapping[str, str] | None = None,
) -> str:
    """A whole ``.tir`` property file as text.

    Parameters
    ----------
    coefficients : mapping
        Upper-case key -> number, SI units (m, N, rad, kg, s, Pa). Non-finite values
        are skipped; ``FITTYP``, ``TYRESIDE`` and ``USE_MODE`` come from the arguments.
    fittyp : int
        6 or 21 (MF 5.2 / PAC2002) or 61 (MF 6.1).
    tyre_side : str
        'LEFT', 'RIGHT' or 'SYMMETRIC'.
    use_mode : int
        Adams USE_MODE (tens digit >= 1: transient).
    pressure_model : bool
        Write NOMPRES (the reader switches the pressure terms on with it).
    title : str
        Lines written as ``$`` comments at the top of the file.
    comments : mapping, optional
        Key -> end-of-line comment.

    Returns
    -------
    str
    """
    if tyre_side.upper() not in _SIDES:
        raise InputError(f"tyre_side must be one of {', '.join(_SIDES)}, got {tyre_side!r}")
    if fittyp not in _FITTYP_NOTES:
        raise InputError(f"fittyp must be one of {sorted(_FITTYP_NOTES)}, got {fittyp!r}")
    comments = dict(comments or {})
    skipped = {"FITTYP", "TYRESIDE", "USE_MODE", "PROPERTY_FILE_FORMAT"}
    if not pressure_model:
        skipped.add("NOMPRES")
    blocks: dict[str, list[str]] = {name: [] for name in _BLOCK_ORDER}
    for key, value in coefficients.items():
        key = key.upper()
        if key in skipped or not math.isfinite(float(value)):
            continue
        blocks[_block_of(key)].append(key)

    rule = "$" + "-" * 70
    out = [rule, *(f"$ {line}".rstrip() for line in title.splitlines()), rule]
    out += ["[MDI_HEADER]", _line("FILE_TYPE", "tir"), _line("FILE_VERSION", 3.0)]
    out += [_line("FILE_FORMAT", "ASCII"), rule, "[UNITS]"]
    out += [_line(k, v) for k, v in _UNITS.items()]
    for name in _BLOCK_ORDER:
        keys = sorted(blocks[name], key=lambda k, n=name: _sort_key(n, k))
        if not keys and name != "MODEL":
            continue
        out += [rule, f"[{name}]"]
        if name == "MODEL":
            out.append(_line("PROPERTY_FILE_FORMAT", "PAC2002"))
            out.append(_line("FITTYP", int(fittyp), _FITTYP_NOTES[fittyp]))
            out.append(_line("USE_MODE", int(use_mode), comments.get("USE_MODE", "")))
            out.append(_line("TYRESIDE", tyre_side.upper(), comments.get("TYRESIDE", "")))
        out += [_line(k, float(coefficients[k]), comments.get(k, "")) for k in keys]
    return "\n".join(out) + "\n"


def write_tir(path: str | Path, coefficients: Mapping[str, float], **options) -> Path:
    """Write a ``.tir`` file (see :func:`tir_text` for ``options``); returns the path."""
    path = Path(path)
    path.write_text(tir_text(coefficients, **options), encoding="utf-8")
    return path


def write_tyre(path: str | Path, tyre, title: str = "", comments=None) -> Path:
    """Write a :class:`~fsae_mbs.tyre.Pac2002Tyre` (its file side, not its mirror).

    Every coefficient of ``tyre.coefficients`` is written, defaults included, so
    ``Pac2002Tyre.from_tir(path)`` gives the same coefficients and forces.
    """
    return write_tir(
        path,
        tyre.coefficients,
        fittyp=tyre.fittyp,
        tyre_side=tyre.tyre_side,
        use_mode=tyre.use_mode,
        pressure_model=tyre.has_pressure_model,
        title=title,
        comments=comments,
    )
