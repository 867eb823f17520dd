"""Read a vehicle folder (``vehicle.toml``, hardpoint CSVs, curves) and set-up files.

Files use the units in their key names and may declare the Adams frame (x rearward,
y right, z up, mm) in ``[hardpoints] frame``, which the hardpoint tables and the
``[mass]`` centre of mass and inertia share; everything returned is SI in the ISO 8855
vehicle frame (x forward, y left, z up). Every failure is one
:class:`~fsae_mbs.errors.InputError` naming the file, the key and the problem; no partial
vehicle is ever returned.
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np

from fsae_mbs.errors import InputError, did_you_mean
from fsae_mbs.io.schema import Table, read_toml
from fsae_mbs.io.tables import parse_float, read_csv_rows, read_numeric_columns
from fsae_mbs.units import MM
from fsae_mbs.vehicle.setup import Setup
from fsae_mbs.vehicle.templates import template_loader
from fsae_mbs.vehicle.vehicle import (
    FSAE_ROAD_FRICTION,
    OPTIONAL_HARDPOINTS,
    REQUIRED_HARDPOINTS,
    Aero,
    AntiRollBar,
    AxleSuspension,
    Brakes,
    DamperCurves,
    EndStops,
    Hardpoint,
    MassProperties,
    Powertrain,
    Steering,
    Vehicle,
)

#: Rotation from a declared file frame to the ISO 8855 vehicle frame.
FRAMES = {"adams": np.diag([-1.0, -1.0, 1.0]), "iso": np.eye(3)}
SYMMETRIES = {"left/right": True, "single": False}
INERTIA_REFERENCES = ("centre_of_mass", "origin")
AXES_MM = ("x_mm", "y_mm", "z_mm")
#: How far a ``single`` hardpoint may lie from the centre plane (and a pair's point must
#: lie beyond it), mm.
CENTRE_PLANE_TOLERANCE_MM = 0.5
VEHICLE_FILE = "vehicle.toml"
BASELINE_SETUP = Path("setups") / "baseline.toml"


def load_setup(path: str | Path) -> Setup:
    """Read and validate a set-up file (see ``vehicles/*/setups/baseline.toml``)."""
    return Setup.from_dict(read_toml(path), source=Path(path))


def load_vehicle(path: str | Path, setup: Setup | str | Path | None = None):
    """Read a vehicle folder into the frozen vehicle of its template.

    ``vehicle.toml``'s ``template`` key names a registered template
    (:mod:`fsae_mbs.vehicle.templates`): ``"multibody"`` (the default: hardpoints, the
    full multibody car, returned as a :class:`Vehicle`), ``"double_track"`` (a car
    without hardpoints for the optimal-control layer, returned as a
    :class:`~fsae_mbs.vehicle.double_track.DoubleTrackVehicle`; it takes no set-up) or
    one a plug-in package registers.

    Parameters
    ----------
    path : path-like
        The vehicle folder (holding ``vehicle.toml``) or the ``vehicle.toml`` file itself.
    setup : Setup or path-like, optional
        The set-up in force; default the folder's ``setups/baseline.toml``.

    Raises
    ------
    InputError
        For any missing, unknown, non-numeric or out-of-range value, naming file and key;
        for an unknown template, listing the registered ones.
    """
    path = Path(path)
    folder = path.parent if path.is_file() else path
    data = Table.read(folder / VEHICLE_FILE)
    return template_loader(data)(folder, data, setup)


def load_multibody(folder: Path, data: Table, setup: Setup | str | Path | None = None) -> Vehicle:
    """The ``multibody`` template: a hardpoint vehicle folder into a frozen :class:`Vehicle`.

    Parameters
    ----------
    folder : Path
        The vehicle folder.
    data : Table
        Its ``vehicle.toml``, as read.
    setup : Setup or path-like, optional
        The set-up in force; default the folder's ``setups/baseline.toml``.
    """
    file = data.file
    data.known(
        "schema_version", "template", "name", "description", "mass", "hardpoints", "front", "rear",
        "dampers", "steering", "brakes", "powertrain", "aero", "tyre", "road",
    )  # fmt: skip
    if data.integer("schema_version") != 1:
        data.fail("schema_version", "only schema_version = 1 is understood")
    rotation, hardpoints = _read_hardpoint_tables(data.table("hardpoints"), folder)
    if not isinstance(setup, Setup):
        setup = load_setup(folder / BASELINE_SETUP if setup is None else setup)
    tyre_file, tyre = _read_tyre(data.table("tyre"), folder)
    vehicle = Vehicle(
        name=data.string("name"),
        description=data.string("description", default=""),
        source_dir=folder.resolve(),
        mass=_read_mass(data.table("mass"), rotation),
        front=_read_axle(data.table("front"), "front", hardpoints["front"]),
        rear=_read_axle(data.table("rear"), "rear", hardpoints["rear"]),
        dampers=_read_dampers(data.table("dampers")),
        steering=_read_steering(data.table("steering")),
        brakes=_read_brakes(data.table("brakes")),
        powertrain=_read_powertrain(data.table("powertrain"), folder),
        aero=_read_aero(data.table("aero")),
        tyre_file=tyre_file,
        tyre=tyre,
        setup=setup,
        road_friction=_read_road(data),
    )
    _check_mass_against_geometry(vehicle, file)
    return vehicle


def _read_hardpoint_tables(
    table: Table, folder: Path
) -> tuple[np.ndarray, dict[str, dict[str, Hardpoint]]]:
    """The declared file frame (its rotation to the vehicle frame) and both axles' points."""
    table.known("frame", "front", "rear")
    rotation = FRAMES[table.string("frame", choices=tuple(FRAMES))]
    return rotation, {
        axle: read_hardpoint_csv(table.file_path(axle, folder), rotation)
        for axle in ("front", "rear")
    }


def read_hardpoint_csv(path: Path, rotation: np.ndarray) -> dict[str, Hardpoint]:
    """Read one hardpoint table (``name,symmetry,x_mm,y_mm,z_mm``; right side of pairs).

    Every row must be a known hardpoint (:data:`REQUIRED_HARDPOINTS`,
    :data:`OPTIONAL_HARDPOINTS`), every required one present, every ``left/right`` row on
    the right side and every ``single`` row on the centre plane (y = 0 within
    :data:`CENTRE_PLANE_TOLERANCE_MM`).

    Parameters
    ----------
    path : Path
        The CSV file.
    rotation : ndarray, shape (3, 3)
        From the file's frame to the vehicle frame.

    Raises
    ------
    InputError
        Naming the file, the row and the problem (an unknown name with the nearest known
        one, a point on the wrong side with its y value).
    """
    points = {}
    for row in read_csv_rows(path, ("name", "symmetry", *AXES_MM)):
        where = f"row {row['_row']} ({row['name']})"
        if row["name"] in points:
            raise InputError("duplicate hardpoint", file=path, key=where)
        _check_known_name(row["name"], path, where)
        if row["symmetry"] not in SYMMETRIES:
            raise InputError(
                f"symmetry '{row['symmetry']}' is not one of {', '.join(SYMMETRIES)}",
                file=path,
                key=where,
            )
        xyz = [parse_float(row[axis], path, f"{where}, {axis}") for axis in AXES_MM]
        position = rotation @ np.array(xyz) * MM
        position.setflags(write=False)
        point = Hardpoint(position, SYMMETRIES[row["symmetry"]])
        _check_side(point, xyz[1], path, where)
        points[row["name"]] = point
    missing = [name for name in REQUIRED_HARDPOINTS if name not in points]
    if missing:
        raise InputError(
            f"missing hardpoint(s): {', '.join(missing)} (every one of "
            f"{', '.join(REQUIRED_HARDPOINTS)} is needed)",
            file=path,
            key=missing[0],
        )
    return points


def _check_known_name(name: str, path: Path, where: str) -> None:
    """Refuse a row no layer reads, naming the nearest known hardpoint."""
    known = (*REQUIRED_HARDPOINTS, *OPTIONAL_HARDPOINTS)
    if name in known:
        return
    hint = did_you_mean(name, known).removeprefix("; ") or f"known names: {', '.join(known)}"
    raise InputError(f"unknown hardpoint '{name}': {hint}", file=path, key=where)


def _check_side(point: Hardpoint, y_file_mm: float, path: Path, where: str) -> None:
    """A left/right row on the right side (y < 0 in ISO), a single row on y = 0."""
    y_mm = point.position[1] / MM
    frames = "y > 0 in an adams-frame table, y < 0 in an iso one"
    if point.paired and not y_mm < -CENTRE_PLANE_TOLERANCE_MM:
        raise InputError(
            f"y_mm = {y_file_mm:g} is not on the right side: 'left/right' rows give the right "
            f"point of the pair ({frames}; the left is its mirror); check the sign of y_mm, "
            "or [hardpoints] frame in vehicle.toml",
            file=path,
            key=f"{where}, y_mm",
        )
    if not point.paired and abs(y_mm) > CENTRE_PLANE_TOLERANCE_MM:
        raise InputError(
            f"y_mm = {y_file_mm:g} is off the centre plane: a 'single' point lies at y = 0 "
            f"(within {CENTRE_PLANE_TOLERANCE_MM:g} mm); a point of a pair is 'left/right'",
            file=path,
            key=f"{where}, y_mm",
        )


def _read_mass(table: Table, rotation: np.ndarray) -> MassProperties:
    """Mass properties given in the hardpoint tables' frame (``rotation`` to the vehicle
    frame), mm and kg mm^2; products of inertia listed as integrals, as Adams does.

    The inertia is about the centre of mass (``inertia_reference = "centre_of_mass"``) or
    about the file frame's origin (``"origin"``, as Adams lists it): then the parallel-axis
    terms of ``total_mass_kg`` at ``centre_of_mass_mm`` are removed, so that changing
    either changes the inertia about the centre of mass, and a warning says so.
    """
    table.known(
        "total_mass_kg", "centre_of_mass_mm", "inertia_reference", "inertia_kg_mm2",
        "unsprung_mass_per_corner_kg", "wheel_spin_inertia_kg_m2",
    )  # fmt: skip
    mass = table.positive("total_mass_kg")
    centre = np.array(table.numbers("centre_of_mass_mm", 3)) * MM
    inertia = _tensor_of_listed(table.numbers("inertia_kg_mm2", 6))
    if table.string("inertia_reference", choices=INERTIA_REFERENCES) == "origin":
        inertia = inertia - mass * (centre @ centre * np.eye(3) - np.outer(centre, centre))
        _warn_origin_inertia(table, inertia)
    if np.any(np.linalg.eigvalsh(inertia) <= 0.0):
        table.fail("inertia_kg_mm2", "not positive definite about the centre of mass")
    centre, inertia = rotation @ centre, rotation @ inertia @ rotation.T
    centre.setflags(write=False)
    inertia.setflags(write=False)
    unsprung = table.positive("unsprung_mass_per_corner_kg")
    if 4.0 * unsprung >= mass:
        table.fail("unsprung_mass_per_corner_kg", "four corners weigh more than the car")
    return MassProperties(
        mass, centre, inertia, unsprung, table.positive("wheel_spin_inertia_kg_m2")
    )


def _tensor_of_listed(values: list[float]) -> np.ndarray:
    """The inertia tensor, kg m^2, of ``Ixx, Iyy, Izz, Ixy, Iyz, Izx`` in kg mm^2."""
    ixx, iyy, izz, ixy, iyz, izx = (value * MM**2 for value in values)
    # Adams lists products of inertia as integrals (the tensor holds their negatives).
    return np.array([[ixx, -ixy, -izx], [-ixy, iyy, -iyz], [-izx, -iyz, izz]])


def _warn_origin_inertia(table: Table, about_centre: np.ndarray) -> None:
    """Say what an inertia about the origin does when the mass or its centre is changed."""
    listed = about_centre / MM**2
    values = [listed[0, 0], listed[1, 1], listed[2, 2], -listed[0, 1], -listed[1, 2]]
    values.append(-listed[2, 0])
    warnings.warn(
        f'{table.file}: [mass] inertia_reference = "origin": the inertia about the centre '
        "of mass is the listed tensor less the parallel-axis terms of total_mass_kg at "
        "centre_of_mass_mm, so changing either changes the yaw, pitch and roll inertia. "
        "To keep today's inertia while changing them, write it about the centre of mass: "
        'inertia_reference = "centre_of_mass" and inertia_kg_mm2 = '
        f"[{', '.join(f'{value:.12g}' for value in values)}]",
        UserWarning,
        stacklevel=2,
    )


def _read_axle(table: Table, axle: str, hardpoints: dict[str, Hardpoint]) -> AxleSuspension:
    table.known(
        "steered", "arb_diameter_mm", "arb_length_mm", "arb_shear_modulus_gpa",
        "bump_stop_clearance_mm", "bump_stop_rate_n_per_m",
        "rebound_stop_clearance_mm", "rebound_stop_rate_n_per_m", "heave_spring_rate_n_per_m",
    )  # fmt: skip
    arb = AntiRollBar(
        diameter_m=table.positive("arb_diameter_mm") * MM,
        length_m=table.positive("arb_length_mm") * MM,
        shear_modulus_pa=table.positive("arb_shear_modulus_gpa") * 1e9,
    )
    stops = EndStops(
        table.positive("bump_stop_clearance_mm") * MM,
        table.non_negative("bump_stop_rate_n_per_m"),
        table.positive("rebound_stop_clearance_mm") * MM,
        table.non_negative("rebound_stop_rate_n_per_m"),
    )
    return AxleSuspension(
        axle=axle,
        hardpoints=hardpoints,
        steered=table.boolean("steered"),
        arb=arb,
        end_stops=stops,
        heave_spring_rate_n_per_m=table.non_negative("heave_spring_rate_n_per_m"),
    )


def _read_dampers(table: Table) -> DamperCurves:
    slopes = ("bump_low_n_s_per_m", "bump_high_n_s_per_m")
    slopes += ("rebound_low_n_s_per_m", "rebound_high_n_s_per_m")
    table.known("knee_speed_bump_m_per_s", "knee_speed_rebound_m_per_s", *slopes)
    return DamperCurves(
        table.positive("knee_speed_bump_m_per_s"),
        table.positive("knee_speed_rebound_m_per_s"),
        *(tuple(table.numbers(key, 6, positive=True)) for key in slopes),
    )


def _read_steering(table: Table) -> Steering:
    table.known(
        "rack_travel_per_steering_wheel_mm_per_rad", "rack_travel_limit_mm",
        "steering_wheel_limit_deg", "torsional_stiffness_nm_per_rad",
    )  # fmt: skip
    return Steering(
        table.positive("rack_travel_per_steering_wheel_mm_per_rad") * MM,
        table.positive("rack_travel_limit_mm") * MM,
        math.radians(table.positive("steering_wheel_limit_deg")),
        table.positive("torsional_stiffness_nm_per_rad", default=None),
    )


def _read_brakes(table: Table) -> Brakes:
    table.known("max_total_torque_nm", "time_constant_s")
    return Brakes(table.positive("max_total_torque_nm"), table.non_negative("time_constant_s"))


def _read_powertrain(table: Table, folder: Path) -> Powertrain:
    table.known(
        "torque_curve", "idle_speed_rpm", "limiter_speed_rpm", "launch_speed_rpm",
        "upshift_speed_rpm", "shift_time_s", "engine_inertia_kg_m2", "engine_drag_torque_nm",
        "primary_ratio", "gear_ratios", "final_drive_ratio", "driveline_efficiency",
        "clutch_capacity_nm", "differential", "differential_preload_nm",
        "differential_bias_ratio",
    )  # fmt: skip
    curve_file = table.file_path("torque_curve", folder)
    curve = read_numeric_columns(curve_file, ("speed_rpm", "torque_nm"))
    speeds = np.array(curve["speed_rpm"])
    if np.any(np.diff(speeds) <= 0.0):
        raise InputError("speed_rpm must increase row by row", file=curve_file)
    if np.any(np.array(curve["torque_nm"]) < 0.0):
        raise InputError("negative full-load torque", file=curve_file)
    idle, limiter = table.positive("idle_speed_rpm"), table.positive("limiter_speed_rpm")
    if not idle < limiter:
        table.fail("limiter_speed_rpm", "must be above idle_speed_rpm")
    return Powertrain(
        torque_curve_rpm=speeds,
        torque_curve_nm=np.array(curve["torque_nm"]),
        idle_speed_rpm=idle,
        limiter_speed_rpm=limiter,
        launch_speed_rpm=table.number("launch_speed_rpm", idle, limiter),
        upshift_speed_rpm=table.number("upshift_speed_rpm", idle, limiter),
        shift_time_s=table.non_negative("shift_time_s"),
        engine_inertia_kg_m2=table.positive("engine_inertia_kg_m2"),
        engine_drag_torque_nm=table.non_negative("engine_drag_torque_nm"),
        primary_ratio=table.positive("primary_ratio"),
        gear_ratios=tuple(table.numbers("gear_ratios", positive=True)),
        final_drive_ratio=table.positive("final_drive_ratio"),
        driveline_efficiency=table.number("driveline_efficiency", 0.05, 1.0),
        clutch_capacity_nm=table.positive("clutch_capacity_nm"),
        differential=table.string("differential", choices=("spool", "limited_slip")),
        differential_preload_nm=table.non_negative("differential_preload_nm"),
        differential_bias_ratio=table.number("differential_bias_ratio", 1.0, 20.0),
    )


def _read_aero(table: Table) -> Aero:
    table.known(
        "downforce_area_m2", "drag_area_m2", "centre_of_pressure_front",
        "air_density_kg_per_m3", "centre_of_pressure_height_mm",
    )  # fmt: skip
    return Aero(
        downforce_area_m2=table.number("downforce_area_m2"),
        drag_area_m2=table.non_negative("drag_area_m2"),
        centre_of_pressure_front=table.fraction("centre_of_pressure_front"),
        air_density_kg_per_m3=table.positive("air_density_kg_per_m3"),
        centre_of_pressure_height_m=table.non_negative("centre_of_pressure_height_mm") * MM,
    )


def _read_road(data: Table) -> float:
    """``[road] friction_scale`` (optional table): the road every layer drives on."""
    table = data.table("road", optional=True)
    table.known("friction_scale")
    return table.number("friction_scale", low=1e-3, high=2.0, default=FSAE_ROAD_FRICTION)


def _read_tyre(table: Table, folder: Path):
    """``[tyre]``: the property file and the tyre its model (``model``, optional) builds."""
    from fsae_mbs.tyre.model import tyre_from_file  # lazy: the tyre package

    table.known("file", "model")
    path = table.file_path("file", folder).resolve()
    model = table.string("model", default=None)
    return path, tyre_from_file(path, model, file=table.file, key=table.dotted("model"))


def _check_mass_against_geometry(vehicle: Vehicle, file: Path) -> None:
    x_cg = vehicle.mass.centre_of_mass_m[0]
    if not vehicle.rear.axle_x_m < x_cg < vehicle.front.axle_x_m:
        raise InputError(
            "centre of mass is not between the axles", file=file, key="mass.centre_of_mass_mm"
        )


#: Former names, kept for readers not yet moved to :mod:`fsae_mbs.io.schema`.
_Table = Table
