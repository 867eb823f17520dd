"""Aerodynamic map for the minimum-lap-time problem: coefficients against ride heights.

Read from ``<vehicle>/aero_map.toml`` (see the reference car's file for the form). Frame
ISO 8855 (x forward, y left, z up); ride-height changes positive when the car rises.
SI inside; the file uses the units in its key names. The evaluation is plain arithmetic,
so it works on floats, numpy arrays and CasADi expressions alike.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from fsae_mbs.errors import InputError
from fsae_mbs.units import MM
from fsae_mbs.vehicle.folder import _Table, read_toml

AERO_MAP_FILE = "aero_map.toml"

#: Input terms of each coefficient, in file-key order.
TERMS = (
    "ride_height_front_per_m",
    "ride_height_rear_per_m",
    "ride_height_front_sq_per_m2",
    "ride_height_rear_sq_per_m2",
    "ride_height_product_per_m2",
    "side_slip_sq_per_rad2",
    "steer_sq_per_rad2",
    "roll_sq_per_rad2",
)
COEFFICIENTS = ("downforce_front", "downforce_rear", "drag")


@dataclass(frozen=True)
class CoefficientMap:
    """One coefficient-area ``C A = nominal + sum(sensitivity * input)``, m^2.

    Attributes
    ----------
    nominal_m2 : float
        Value at design ride heights, zero side-slip, steer and roll, m^2.
    sensitivities : tuple of float
        One per entry of :data:`TERMS` (m^2 per m, per m^2 or per rad^2).
    """

    nominal_m2: float
    sensitivities: tuple[float, ...]

    def __call__(self, dh_front, dh_rear, side_slip, steer, roll):
        """The coefficient-area, m^2, at ride-height changes (m) and angles (rad)."""
        inputs = (
            dh_front,
            dh_rear,
            dh_front**2,
            dh_rear**2,
            dh_front * dh_rear,
            side_slip**2,
            steer**2,
            roll**2,
        )
        value = self.nominal_m2
        for sensitivity, term in zip(self.sensitivities, inputs, strict=True):
            if sensitivity != 0.0:
                value = value + sensitivity * term
        return value


@dataclass(frozen=True)
class AeroMap:
    """Downforce at each axle and drag as functions of ride heights and attitude.

    Attributes
    ----------
    downforce_front, downforce_rear, drag : CoefficientMap
        ClA at the front axle, ClA at the rear axle, CdA (drag at the centre of mass).
    design_clearance_front_m, design_clearance_rear_m : float
        Ground clearance of the aero surfaces at design position, m.
    minimum_clearance_front_m, minimum_clearance_rear_m : float
        The least clearance allowed (floor protection), m.
    source : Path or None
        The file read.
    """

    downforce_front: CoefficientMap
    downforce_rear: CoefficientMap
    drag: CoefficientMap
    design_clearance_front_m: float
    design_clearance_rear_m: float
    minimum_clearance_front_m: float
    minimum_clearance_rear_m: float
    source: Path | None = None

    def coefficients(self, dh_front, dh_rear, side_slip=0.0, steer=0.0, roll=0.0):
        """``(ClA_front, ClA_rear, CdA)``, m^2.

        Parameters
        ----------
        dh_front, dh_rear : float, array or CasADi expression
            Ride-height changes from design, m (positive = higher).
        side_slip, steer, roll : float, array or CasADi expression
            Side-slip angle, front road-wheel steer and roll angle, rad.
        """
        args = (dh_front, dh_rear, side_slip, steer, roll)
        return self.downforce_front(*args), self.downforce_rear(*args), self.drag(*args)

    @property
    def minimum_drop_front_m(self) -> float:
        """The largest allowed fall of the front ride height below design, m (> 0)."""
        return self.design_clearance_front_m - self.minimum_clearance_front_m

    @property
    def minimum_drop_rear_m(self) -> float:
        """The largest allowed fall of the rear ride height below design, m (> 0)."""
        return self.design_clearance_rear_m - self.minimum_clearance_rear_m


def load_aero_map(vehicle, path: str | Path | None = None) -> AeroMap:
    """Read the aero map of ``vehicle`` (``<vehicle dir>/aero_map.toml`` by default).

    Parameters
    ----------
    vehicle : Vehicle
        The car; its ``aero`` block must agree with the map at design (ClA, front share,
        CdA to 0.5 %), so that the lap-time layers share one aerodynamic baseline.
    path : path-like, optional
        Another map file.

    Raises
    ------
    InputError
        Missing file, unknown or missing key, non-numeric value, a minimum clearance above
        the design one, or a map that contradicts ``vehicle.toml``.
    """
    file = Path(path) if path is not None else Path(vehicle.source_dir) / AERO_MAP_FILE
    data = _Table(read_toml(file), file)
    data.known("schema_version", "ride_height", *COEFFICIENTS)
    if data.integer("schema_version") != 1:
        raise InputError("only schema_version = 1 is understood", file=file, key="schema_version")
    heights = data.table("ride_height")
    heights.known("design_front_mm", "design_rear_mm", "minimum_front_mm", "minimum_rear_mm")
    clearance = {key: heights.non_negative(key) * MM for key in heights.data}
    for axle in ("front", "rear"):
        if clearance[f"minimum_{axle}_mm"] > clearance[f"design_{axle}_mm"]:
            raise InputError(
                "minimum clearance above the design clearance",
                file,
                f"ride_height.minimum_{axle}_mm",
            )
    maps = {name: _coefficient_map(data.table(name)) for name in COEFFICIENTS}
    aero_map = AeroMap(
        **maps,
        design_clearance_front_m=clearance["design_front_mm"],
        design_clearance_rear_m=clearance["design_rear_mm"],
        minimum_clearance_front_m=clearance["minimum_front_mm"],
        minimum_clearance_rear_m=clearance["minimum_rear_mm"],
        source=file,
    )
    _check_against_vehicle(aero_map, vehicle.aero, file)
    return aero_map


def _coefficient_map(table: _Table) -> CoefficientMap:
    table.known("nominal_m2", *TERMS)
    return CoefficientMap(table.number("nominal_m2"), tuple(table.number(key) for key in TERMS))


def _check_against_vehicle(aero_map: AeroMap, aero, file: Path) -> None:
    front, rear, drag = aero_map.coefficients(0.0, 0.0)
    expected = {
        "downforce_front.nominal_m2": aero.downforce_area_m2 * aero.centre_of_pressure_front,
        "downforce_rear.nominal_m2": aero.downforce_area_m2 * (1 - aero.centre_of_pressure_front),
        "drag.nominal_m2": aero.drag_area_m2,
    }
    for (key, want), have in zip(expected.items(), (front, rear, drag), strict=True):
        if not math.isclose(have, want, rel_tol=5e-3, abs_tol=1e-3):
            raise InputError(
                f"{have:g} m^2 contradicts vehicle.toml [aero] (which gives {want:g} m^2 at "
                "design ride heights)",
                file=file,
                key=key,
            )
