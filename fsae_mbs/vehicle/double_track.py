"""A car described without hardpoints: the ``double_track`` template of ``vehicle.toml``.

A vehicle folder whose ``vehicle.toml`` says ``template = "double_track"`` carries only
what the optimal-control layer's double-track model needs (mass, axles, aero, a
constant-power drive, brakes, limits and a tyre given as numbers, whose ``[tyre] model``
is a registered tyre model, default ``simple_pacejka``: a :class:`~fsae_mbs.tyre.
simple_pacejka.SimplePacejkaTyre`, or a subclass of it, since the optimal-control layer
reads its peaks); :func:`load_double_track` reads it into a frozen
:class:`DoubleTrackVehicle`, refusing a folder that lacks any of it or is given a set-up
(the error names the file and the dotted key). An optional ``heave_spring_case.toml``
beside it holds a published suspension/aero case (:func:`load_heave_spring_case`).

Frame ISO 8855 (x forward, y left, z up); SI units; key names carry their units. The
case file and its tables keep the source's SAE axes (z down), as the file says; the
conversion to ISO happens in :mod:`fsae_mbs.ocp.double_track`.
"""

from __future__ import annotations

import csv
import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fsae_mbs.errors import InputError
from fsae_mbs.io.schema import Table

HEAVE_CASE_FILE = "heave_spring_case.toml"


@dataclass(frozen=True)
class DoubleTrackVehicle:
    """The numbers of a double-track car given as data (SI, ISO 8855).

    Attributes
    ----------
    name, description : str
    source_dir : Path
    mass_kg, yaw_inertia_kg_m2, cg_height_m : float
    cg_to_front_axle_m, cg_to_rear_axle_m : float
        Horizontal distances from the centre of mass to the axles (both > 0), m.
    front_track_m, rear_track_m : float
    roll_balance_front : float
        Front share of the lateral load transfer, 0-1.
    air_density_kg_per_m3, reference_area_m2 : float
    drag_coefficient, lift_coefficient : float
        On the reference area; lift is downforce (> 0 pushes the car down), -.
    centre_of_pressure_behind_cg_m : float
        Where the downforce acts, behind the centre of mass, m.
    max_power_w : float
        Constant power at the driven (rear) wheels, W.
    differential_stiffness_nm_s_per_rad : float
        Viscous coupling of the rear wheels, N m s/rad.
    max_brake_torque_per_axle_nm : float
    brake_front_share : float
        Front share of the braking torque, 0-1.
    min_speed_m_per_s, max_speed_m_per_s : float
    max_steer_rad : float
    tyre : SimplePacejkaTyre
        The tyre of all four wheels (built by the ``[tyre] model``).
    """

    name: str
    description: str
    source_dir: Path
    mass_kg: float
    yaw_inertia_kg_m2: float
    cg_height_m: float
    cg_to_front_axle_m: float
    cg_to_rear_axle_m: float
    front_track_m: float
    rear_track_m: float
    roll_balance_front: float
    air_density_kg_per_m3: float
    reference_area_m2: float
    drag_coefficient: float
    lift_coefficient: float
    centre_of_pressure_behind_cg_m: float
    max_power_w: float
    differential_stiffness_nm_s_per_rad: float
    max_brake_torque_per_axle_nm: float
    brake_front_share: float
    min_speed_m_per_s: float
    max_speed_m_per_s: float
    max_steer_rad: float
    tyre: object

    @property
    def wheelbase_m(self) -> float:
        """Wheelbase, m."""
        return self.cg_to_front_axle_m + self.cg_to_rear_axle_m

    def on_road(self, road_friction):
        """The car itself: the road lives in the car model (``CarModel.road_friction``)."""
        return self


def load_double_track(
    folder: str | Path, data: Table | None = None, setup=None
) -> DoubleTrackVehicle:
    """Read a ``template = "double_track"`` vehicle folder (the ``double_track`` template).

    Parameters
    ----------
    folder : path-like
        The folder holding ``vehicle.toml``.
    data : Table, optional
        The file already read.
    setup : None
        A double-track car has no set-up: anything but None is refused.

    Raises
    ------
    InputError
        For a set-up, a missing table or key (named with the file), an unknown key, or a
        value out of its range.
    """
    folder = Path(folder)
    data = data or Table.read(folder / "vehicle.toml")
    if setup is not None:
        data.fail("template", "a double_track car takes no set-up file")
    data.known(
        "schema_version", "template", "name", "description", "mass", "axles", "aero",
        "powertrain", "brakes", "limits", "tyre",
    )  # fmt: skip
    if data.integer("schema_version") != 1:
        data.fail("schema_version", "only schema_version = 1 is understood")
    mass, axles, aero = data.table("mass"), data.table("axles"), data.table("aero")
    power, brakes, limits = data.table("powertrain"), data.table("brakes"), data.table("limits")
    mass.known(
        "total_mass_kg", "yaw_inertia_kg_m2", "cg_height_m", "cg_to_front_axle_m",
        "cg_to_rear_axle_m",
    )  # fmt: skip
    axles.known(
        "front_track_m", "rear_track_m", "front_wheel_inertia_kg_m2", "rear_wheel_inertia_kg_m2",
        "roll_balance_front",
    )  # fmt: skip
    aero.known(
        "air_density_kg_per_m3", "reference_area_m2", "drag_coefficient", "lift_coefficient",
        "centre_of_pressure_behind_cg_m",
    )  # fmt: skip
    power.known("max_power_w", "driven_axle", "differential_stiffness_nm_s_per_rad")
    power.string("driven_axle", choices=("rear",))
    brakes.known("max_torque_per_axle_nm", "front_share")
    limits.known("min_speed_kph", "max_speed_kph", "max_steer_deg")
    min_speed = limits.positive("min_speed_kph") / 3.6
    max_speed = limits.positive("max_speed_kph") / 3.6
    if not min_speed < max_speed:
        limits.fail("max_speed_kph", "must exceed min_speed_kph")
    return DoubleTrackVehicle(
        name=data.string("name"),
        description=data.string("description", default=""),
        source_dir=folder.resolve(),
        mass_kg=mass.positive("total_mass_kg"),
        yaw_inertia_kg_m2=mass.positive("yaw_inertia_kg_m2"),
        cg_height_m=mass.positive("cg_height_m"),
        cg_to_front_axle_m=mass.positive("cg_to_front_axle_m"),
        cg_to_rear_axle_m=mass.positive("cg_to_rear_axle_m"),
        front_track_m=axles.positive("front_track_m"),
        rear_track_m=axles.positive("rear_track_m"),
        roll_balance_front=axles.fraction("roll_balance_front"),
        air_density_kg_per_m3=aero.positive("air_density_kg_per_m3"),
        reference_area_m2=aero.positive("reference_area_m2"),
        drag_coefficient=aero.non_negative("drag_coefficient"),
        lift_coefficient=aero.number("lift_coefficient"),
        centre_of_pressure_behind_cg_m=aero.number("centre_of_pressure_behind_cg_m"),
        max_power_w=power.positive("max_power_w"),
        differential_stiffness_nm_s_per_rad=power.non_negative(
            "differential_stiffness_nm_s_per_rad"
        ),
        max_brake_torque_per_axle_nm=brakes.positive("max_torque_per_axle_nm"),
        brake_front_share=brakes.fraction("front_share"),
        min_speed_m_per_s=min_speed,
        max_speed_m_per_s=max_speed,
        max_steer_rad=math.radians(limits.number("max_steer_deg", 0.1, 60.0)),
        tyre=_read_tyre(data.table("tyre")),
    )


def _read_tyre(table: Table):
    """``[tyre]``: the tyre its ``model`` (default ``simple_pacejka``) builds from the
    table's other numbers (the model's ``from_dict``)."""
    from fsae_mbs.tyre.model import DEFAULT_TABLE_MODEL, checked_tyre, tyre_model  # lazy: tyre

    name = table.string("model", default=DEFAULT_TABLE_MODEL)
    model = tyre_model(name, table.file, table.dotted("model"))
    if not hasattr(model, "from_dict"):
        table.fail("model", f"tyre model {name!r} is not given as numbers (it has no from_dict)")
    values = {key: table.value(key) for key in table.keys() if key != "model"}
    try:
        tyre = model.from_dict(values, file=table.file)
    except InputError as error:
        key = table.dotted(error.key) if error.key else table.name
        if "missing key" in error.problem:
            missing = _missing_tyre_keys(model, values)
            key = table.dotted(missing[0]) if missing else key
        raise InputError(error.problem, file=table.file, key=key) from None
    return checked_tyre(tyre, name, table.file, table.dotted("model"))


def _missing_tyre_keys(model: type, values: dict) -> list[str]:
    """The required fields of a dataclass tyre ``model`` that ``values`` lacks."""
    if not dataclasses.is_dataclass(model):
        return []
    return [
        f.name
        for f in dataclasses.fields(model)
        if f.default is dataclasses.MISSING and f.name not in values
    ]


# -- the published heave-spring / ride-height case ------------------------------------------
@dataclass(frozen=True)
class HeaveSpringCase:
    """The heave-spring meta-model, ride-height aero map and bounds of a published case.

    Everything in the source's SAE axes (z down: a positive ride height is closer to the
    road; tyre loads negative) and the source's units, as in the files.

    Attributes
    ----------
    metamodel : dict
        ``{"h_f", "phi_f", "h_r", "phi_r"}`` -> the 10 coefficients of the full quadratic
        in ``(Fl, Fr, Kh)`` (kN, kN/m) giving mm or rad; term order
        :data:`fsae_mbs.ocp.metamodel.TERM_NAMES`.
    aero_map : dict
        ``{"C_Lf", "C_Lr", "C_D"}`` -> ``{input: sensitivity}`` with ``"nominal"``; inputs
        ``h_f``, ``h_r`` (m), ``h_f^2``, ``h_r^2``, ``h_f h_r`` (m^2), ``beta^2``,
        ``delta^2``, ``phi^2`` (rad^2).
    static_ride_height_front_mm, static_ride_height_rear_mm : float
    front_ride_height_bound_mm : float
        The front ride height may not exceed this (closer to the road), mm.
    ride_height_offset_front_mm, ride_height_offset_rear_mm : (float, float)
    heave_stiffness_offset_front_kn_per_m, heave_stiffness_offset_rear_kn_per_m : (float, float)
    source : Path
    """

    metamodel: dict
    aero_map: dict
    static_ride_height_front_mm: float
    static_ride_height_rear_mm: float
    front_ride_height_bound_mm: float
    ride_height_offset_front_mm: tuple
    ride_height_offset_rear_mm: tuple
    heave_stiffness_offset_front_kn_per_m: tuple
    heave_stiffness_offset_rear_kn_per_m: tuple
    source: Path


METAMODEL_COLUMNS = ("1", "Fl", "Fr", "Kh", "Fl^2", "Fl Fr", "Fl Kh", "Fr^2", "Fr Kh", "Kh^2")
METAMODEL_ROWS = ("h_f", "phi_f", "h_r", "phi_r")
AERO_COLUMNS = ("C_Lf", "C_Lr", "C_D")
AERO_INPUTS = ("nominal", "h_f", "h_r", "h_f^2", "h_r^2", "h_f h_r", "beta^2", "delta^2", "phi^2")


def load_heave_spring_case(folder: str | Path) -> HeaveSpringCase:
    """Read ``<folder>/heave_spring_case.toml`` and the two tables it names.

    Raises
    ------
    InputError
        Missing file or key, an unknown key, a bound pair that does not contain 0, a table
        row or column that is missing or not a number.
    """
    file = Path(folder) / HEAVE_CASE_FILE
    data = Table.read(file)
    data.known(
        "schema_version", "metamodel", "aero_map", "static_ride_height_front_mm",
        "static_ride_height_rear_mm", "front_ride_height_bound_mm", "free",
    )  # fmt: skip
    if data.integer("schema_version") != 1:
        data.fail("schema_version", "only schema_version = 1 is understood")
    free = data.table("free")
    names = (
        "ride_height_offset_front_mm", "ride_height_offset_rear_mm",
        "heave_stiffness_offset_front_kn_per_m", "heave_stiffness_offset_rear_kn_per_m",
    )  # fmt: skip
    free.known(*names)
    bounds = {}
    for name in names:
        low, high = free.numbers(name, length=2)
        if not low <= 0.0 <= high:
            free.fail(name, f"[{low}, {high}] must contain 0 (the set-up)")
        bounds[name] = (low, high)
    return HeaveSpringCase(
        metamodel=_read_rows(
            data.file_path("metamodel", file.parent), "output", METAMODEL_ROWS, METAMODEL_COLUMNS
        ),
        aero_map=_read_columns(
            data.file_path("aero_map", file.parent), "input", AERO_INPUTS, AERO_COLUMNS
        ),
        static_ride_height_front_mm=data.number("static_ride_height_front_mm"),
        static_ride_height_rear_mm=data.number("static_ride_height_rear_mm"),
        front_ride_height_bound_mm=data.number("front_ride_height_bound_mm"),
        source=file,
        **bounds,
    )


def _read_table(path: Path, first: str) -> tuple[list[str], dict[str, list[str]]]:
    lines = [line for line in path.read_text().splitlines() if not line.startswith("#")]
    rows = list(csv.reader(line for line in lines if line.strip()))
    if not rows or rows[0][0].strip() != first:
        raise InputError(f"the header must start with {first!r}", file=path)
    header = [cell.strip() for cell in rows[0][1:]]
    return header, {row[0].strip(): [cell.strip() for cell in row[1:]] for row in rows[1:]}


def _number(path: Path, row: str, column: str, text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"{text!r} is not a number", file=path, key=f"{row}.{column}") from None
    if not math.isfinite(value):
        raise InputError("not a finite number", file=path, key=f"{row}.{column}")
    return value


def _read_rows(path: Path, first: str, rows: tuple, columns: tuple) -> dict:
    """Rows named ``rows`` of a CSV whose header is ``first, *columns``."""
    header, table = _read_table(path, first)
    if tuple(header) != columns:
        raise InputError(f"columns must be {', '.join(columns)}", file=path, key="header")
    out = {}
    for row in rows:
        if row not in table:
            raise InputError("missing row", file=path, key=row)
        out[row] = np.array(
            [_number(path, row, c, t) for c, t in zip(columns, table[row], strict=True)]
        )
    return out


def _read_columns(path: Path, first: str, inputs: tuple, columns: tuple) -> dict:
    """Columns ``columns`` of a CSV whose rows are named from ``inputs`` (absent rows: 0)."""
    header, table = _read_table(path, first)
    for column in columns:
        if column not in header:
            raise InputError("missing column", file=path, key=column)
    for row in table:
        if row not in inputs:
            raise InputError(f"unknown row (known: {', '.join(inputs)})", file=path, key=row)
    if "nominal" not in table:
        raise InputError("missing row", file=path, key="nominal")
    return {
        column: {
            row: _number(path, row, column, values[header.index(column)])
            for row, values in table.items()
        }
        for column in columns
    }
