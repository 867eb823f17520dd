"""The vehicle: a frozen tree of subsystem data, no Exudyn.

Frame: ISO 8855 vehicle axes fixed to the chassis at design position, x forward, y left,
z up, origin that of the hardpoint tables (their x and y negated), the ground at z = 0.
All values SI.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from fsae_mbs._frozen import FrozenMap, ValueEquality
from fsae_mbs.errors import InputError
from fsae_mbs.units import G
from fsae_mbs.vehicle.setup import DamperClicks, Setup

#: Road friction of the FSAE events, as a fraction of the tyre file's test surface (a cold
#: tyre on asphalt against the tyre-test belt): every layer's default road.
FSAE_ROAD_FRICTION = 0.75

SIDES = ("left", "right")
AXLES = ("front", "rear")
CORNERS = (("front", "left"), ("front", "right"), ("rear", "left"), ("rear", "right"))
#: Short corner names used in channels and reports.
CORNER_CODES = {corner: corner[0][0] + corner[1][0] for corner in CORNERS}  # ('front','left')->'fl'

#: Hardpoints every corner needs: each one the kinematics or the multibody model reads
#: (``ride_height`` is the point whose height above the road is the axle's ride height).
REQUIRED_HARDPOINTS = (
    "lca_front",
    "lca_rear",
    "lca_outer",
    "uca_front",
    "uca_rear",
    "uca_outer",
    "tierod_inner",
    "tierod_outer",
    "prod_outboard",
    "prod_inboard",
    "BC_axis",
    "BC_center",
    "damper_outboard",
    "damper_inboard",
    "arb_droplink",
    "arb_bend",
    "arb_center",
    "ride_height",
    "wheel_center",
)
#: Hardpoints a table may list that no layer reads (the source's drive-shaft inner joint).
OPTIONAL_HARDPOINTS = ("drive_shaft_inr",)


def _frozen_array(values) -> np.ndarray:
    array = np.array(values, dtype=float)
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class Hardpoint(ValueEquality):
    """A named point of a suspension table.

    Attributes
    ----------
    position : ndarray, shape (3,)
        Right-side position for paired points, the point itself for single ones, m.
    paired : bool
        True for a left/right pair (left = mirror y -> -y), False for a single point.
    """

    position: np.ndarray
    paired: bool

    def at(self, side: str) -> np.ndarray:
        """Position on ``side`` (``"left"`` or ``"right"``), m."""
        if self.paired and side == "left":
            return self.position * np.array([1.0, -1.0, 1.0])
        return self.position.copy()


@dataclass(frozen=True)
class FourSlopeDamper:
    """Four-slope damper curve, rebound (extension) positive: force linear in speed with a
    low-speed slope up to each knee speed and a high-speed slope beyond, continuous there.

    Attributes
    ----------
    knee_bump_m_per_s, knee_rebound_m_per_s : float
        Knee speeds (magnitudes), m/s.
    bump_low, bump_high, rebound_low, rebound_high : float
        Slopes, N s/m.
    """

    knee_bump_m_per_s: float
    knee_rebound_m_per_s: float
    bump_low: float
    bump_high: float
    rebound_low: float
    rebound_high: float

    def force(self, speed_m_per_s):
        """Damper force, N (positive resisting extension), at extension speed, m/s.

        Works on floats and numpy arrays.
        """
        v = np.asarray(speed_m_per_s, dtype=float)
        v0r, v0b = self.knee_rebound_m_per_s, -self.knee_bump_m_per_s
        rebound = np.where(
            v > v0r, self.rebound_high * (v - v0r) + self.rebound_low * v0r, self.rebound_low * v
        )
        bump = np.where(
            v > v0b, self.bump_low * v, self.bump_high * (v - v0b) + self.bump_low * v0b
        )
        force = np.where(v > 0.0, rebound, bump)
        return float(force) if force.ndim == 0 else force


@dataclass(frozen=True)
class DamperCurves:
    """Four-slope coefficients for every clicker position (index = click)."""

    knee_bump_m_per_s: float
    knee_rebound_m_per_s: float
    bump_low: tuple[float, ...]
    bump_high: tuple[float, ...]
    rebound_low: tuple[float, ...]
    rebound_high: tuple[float, ...]

    def at(self, clicks: DamperClicks) -> FourSlopeDamper:
        """The damper curve of a clicker setting."""
        return FourSlopeDamper(
            self.knee_bump_m_per_s,
            self.knee_rebound_m_per_s,
            self.bump_low[clicks.bump_low],
            self.bump_high[clicks.bump_high],
            self.rebound_low[clicks.rebound_low],
            self.rebound_high[clicks.rebound_high],
        )


@dataclass(frozen=True)
class AntiRollBar:
    """Solid torsion bar with a lever at ``arb_bend`` and droplinks to the rockers.

    The lever's length is the set-up's anti-roll rocker height
    (``AxleSettings.arb_rocker_lever_m``); the bar's rate at the rockers is
    ``torsional_rate (r / h)^2`` for a droplink pick-up at radius r on the rocker.

    Attributes
    ----------
    diameter_m, length_m : float
        Bar diameter and active length, m.
    shear_modulus_pa : float
        Shear modulus of the bar material, Pa.
    """

    diameter_m: float
    length_m: float
    shear_modulus_pa: float

    @property
    def torsional_rate_nm_per_rad(self) -> float:
        """G pi d^4 / (32 L), N m/rad."""
        return self.shear_modulus_pa * np.pi * self.diameter_m**4 / (32.0 * self.length_m)


@dataclass(frozen=True)
class EndStops:
    """Coil-over end stops as damper travel from the design length (m) and rates (N/m)."""

    bump_clearance_m: float
    bump_rate_n_per_m: float
    rebound_clearance_m: float
    rebound_rate_n_per_m: float


@dataclass(frozen=True)
class AxleSuspension:
    """Template data of one axle's double-wishbone push-rod suspension.

    Attributes
    ----------
    axle : str
        ``"front"`` or ``"rear"``.
    hardpoints : Mapping[str, Hardpoint]
        Named points in the vehicle frame, m.
    steered : bool
        True where the tie rods hang on the steering rack.
    arb : AntiRollBar
    end_stops : EndStops
    heave_spring_rate_n_per_m : float
        Third spring between the two rockers; 0 where none is fitted.
    """

    axle: str
    hardpoints: Mapping[str, Hardpoint]
    steered: bool
    arb: AntiRollBar
    end_stops: EndStops
    heave_spring_rate_n_per_m: float

    def __post_init__(self):
        object.__setattr__(self, "hardpoints", FrozenMap(self.hardpoints))

    def points(self, side: str) -> dict[str, np.ndarray]:
        """All hardpoints of the corner on ``side``, m (a fresh, writable dict)."""
        return {name: point.at(side) for name, point in self.hardpoints.items()}

    @property
    def track_m(self) -> float:
        """Track width between the wheel centres at design, m."""
        return 2.0 * abs(float(self.hardpoints["wheel_center"].position[1]))

    @property
    def axle_x_m(self) -> float:
        """Longitudinal position of the wheel centres, m (vehicle frame)."""
        return float(self.hardpoints["wheel_center"].position[0])


@dataclass(frozen=True, eq=False)
class MassProperties(ValueEquality):
    """Mass of the whole car with driver.

    Attributes
    ----------
    total_mass_kg : float
    centre_of_mass_m : ndarray, shape (3,)
        Vehicle frame, m.
    inertia_kg_m2 : ndarray, shape (3, 3)
        Inertia tensor about the centre of mass, vehicle axes, kg m^2.
    unsprung_mass_per_corner_kg : float
        Part of the total carried by each wheel centre (wheel, tyre, upright, brake), kg.
    wheel_spin_inertia_kg_m2 : float
        Spin inertia of one wheel assembly, kg m^2.
    """

    total_mass_kg: float
    centre_of_mass_m: np.ndarray
    inertia_kg_m2: np.ndarray
    unsprung_mass_per_corner_kg: float
    wheel_spin_inertia_kg_m2: float


@dataclass(frozen=True)
class Steering:
    """Rack-and-pinion steering.

    Attributes
    ----------
    rack_travel_per_steering_wheel_m_per_rad : float
        Rack displacement per steering-wheel angle, m/rad. A positive steering-wheel angle
        steers left (ISO 8855) and moves the rack towards +y.
    rack_travel_limit_m : float
        Largest rack displacement either way, m.
    steering_wheel_limit_rad : float
        Largest steering-wheel angle either way, rad.
    torsional_stiffness_nm_per_rad : float or None
        Torsional stiffness of the steering system (column, joints, pinion and rack
        mountings) between the steering wheel and the rack, at the steering wheel, N m/rad:
        the rack gives way by ``p T / k`` under a steering-wheel torque ``T`` (p the rack
        travel per angle). None (or infinite): a rigid steering.
    """

    rack_travel_per_steering_wheel_m_per_rad: float
    rack_travel_limit_m: float
    steering_wheel_limit_rad: float
    torsional_stiffness_nm_per_rad: float | None = None

    @property
    def rigid(self) -> bool:
        """True without a finite torsional stiffness (the rack follows the wheel exactly)."""
        k = self.torsional_stiffness_nm_per_rad
        return k is None or math.isinf(k)


@dataclass(frozen=True)
class Brakes:
    """Brake torque at full pedal, split by the set-up's brake balance.

    Attributes
    ----------
    max_total_torque_nm : float
        Sum over the four wheels at full pedal, N m.
    time_constant_s : float
        First-order lag of the brake torque behind the pedal, s.
    """

    max_total_torque_nm: float
    time_constant_s: float

    def max_wheel_torque_nm(self, axle: str, brake_balance_front: float) -> float:
        """Full-pedal torque of one wheel on ``axle``, N m."""
        share = brake_balance_front if axle == "front" else 1.0 - brake_balance_front
        return 0.5 * share * self.max_total_torque_nm


@dataclass(frozen=True, eq=False)
class Powertrain(ValueEquality):
    """Engine, clutch, gearbox and rear differential.

    Attributes
    ----------
    torque_curve_rpm, torque_curve_nm : ndarray
        Full-load torque map at the crank, rev/min and N m.
    gear_ratios : tuple of float
        Gearbox ratios, first to top.
    primary_ratio, final_drive_ratio : float
    driveline_efficiency : float
        Crank-to-wheel efficiency, 0-1.
    differential : str
        ``"spool"`` or ``"limited_slip"``.
    """

    torque_curve_rpm: np.ndarray
    torque_curve_nm: np.ndarray
    idle_speed_rpm: float
    limiter_speed_rpm: float
    launch_speed_rpm: float
    upshift_speed_rpm: float
    shift_time_s: float
    engine_inertia_kg_m2: float
    engine_drag_torque_nm: float
    primary_ratio: float
    gear_ratios: tuple[float, ...]
    final_drive_ratio: float
    driveline_efficiency: float
    clutch_capacity_nm: float
    differential: str
    differential_preload_nm: float
    differential_bias_ratio: float

    def full_load_torque_nm(self, speed_rpm):
        """Full-load crank torque, N m, at engine speed, rev/min (0 beyond the limiter)."""
        torque = np.interp(speed_rpm, self.torque_curve_rpm, self.torque_curve_nm, right=0.0)
        return float(torque) if np.ndim(torque) == 0 else torque

    def overall_ratio(self, gear: int) -> float:
        """Crank speed / wheel speed in ``gear`` (1-based)."""
        return self.primary_ratio * self.gear_ratios[gear - 1] * self.final_drive_ratio


@dataclass(frozen=True)
class Aero:
    """Constant-coefficient aerodynamics.

    Attributes
    ----------
    downforce_area_m2, drag_area_m2 : float
        ClA and CdA, m^2.
    centre_of_pressure_front : float
        Fraction of the downforce on the front axle.
    air_density_kg_per_m3 : float
    centre_of_pressure_height_m : float
        Height of the drag force above the ground, m.
    """

    downforce_area_m2: float
    drag_area_m2: float
    centre_of_pressure_front: float
    air_density_kg_per_m3: float
    centre_of_pressure_height_m: float

    def downforce_n(self, speed_m_per_s):
        """Total downforce, N."""
        return 0.5 * self.air_density_kg_per_m3 * self.downforce_area_m2 * speed_m_per_s**2

    def drag_n(self, speed_m_per_s):
        """Drag force, N."""
        return 0.5 * self.air_density_kg_per_m3 * self.drag_area_m2 * speed_m_per_s**2


@dataclass(frozen=True)
class Vehicle:
    """A complete car: data only. Build it with :func:`fsae_mbs.load_vehicle`.

    Attributes
    ----------
    name : str
    source_dir : Path
        The vehicle folder it was read from.
    mass : MassProperties
    front, rear : AxleSuspension
    dampers : DamperCurves
    steering : Steering
    brakes : Brakes
    powertrain : Powertrain
    aero : Aero
    tyre_file : Path
        The PAC2002 property file (all four wheels).
    setup : Setup
        The set-up in force.
    tyre : Pac2002Tyre
        The tyre read from ``tyre_file`` once, at load (every layer uses this object).
    road_friction : float
        Friction of the road every layer drives on, as a fraction of the tyre file's test
        surface (applied through the tyre's friction scaling); default
        :data:`FSAE_ROAD_FRICTION`.
    """

    name: str
    source_dir: Path
    mass: MassProperties
    front: AxleSuspension
    rear: AxleSuspension
    dampers: DamperCurves
    steering: Steering
    brakes: Brakes
    powertrain: Powertrain
    aero: Aero
    tyre_file: Path
    setup: Setup
    description: str = ""
    road_friction: float = FSAE_ROAD_FRICTION
    tyre: object = field(default=None, compare=False, repr=False)
    extra: Mapping[str, object] = field(default_factory=FrozenMap)

    def __post_init__(self):
        object.__setattr__(self, "extra", FrozenMap(self.extra))

    def with_setup(self, setup: Setup) -> Vehicle:
        """A copy of the car with ``setup`` in force."""
        return dataclasses.replace(self, setup=setup)

    def on_road(self, friction: float | None) -> Vehicle:
        """A copy of the car on a road of ``friction`` (None: this car unchanged)."""
        if friction is None or friction == self.road_friction:
            return self
        if not (math.isfinite(friction) and 0.0 < friction <= 2.0):
            raise InputError(
                f"road friction must be in (0, 2], got {friction}", key="road_friction"
            )
        return dataclasses.replace(self, road_friction=float(friction))

    def axle(self, axle: str) -> AxleSuspension:
        """The suspension of ``"front"`` or ``"rear"``."""
        return {"front": self.front, "rear": self.rear}[axle]

    @property
    def wheelbase_m(self) -> float:
        """Distance between the axles, m."""
        return abs(self.front.axle_x_m - self.rear.axle_x_m)

    def damper(self, axle: str) -> FourSlopeDamper:
        """The damper curve of ``axle`` at the set-up's clicker positions."""
        return self.dampers.at(self.setup.axle(axle).damper_clicks)

    def static_axle_loads_n(self, gravity: float = G) -> dict[str, float]:
        """Rigid-body static load on each axle from the centre of mass, N."""
        x_cg = float(self.mass.centre_of_mass_m[0])
        x_front, x_rear = self.front.axle_x_m, self.rear.axle_x_m
        weight = self.mass.total_mass_kg * gravity
        front = weight * (x_cg - x_rear) / (x_front - x_rear)
        return {"front": front, "rear": weight - front}

    def sprung_mass_properties(self) -> tuple[float, np.ndarray, np.ndarray]:
        """Mass, centre of mass and inertia (about its own centre) of the sprung part.

        The unsprung mass of each corner is taken as a point mass at its wheel centre.

        Returns
        -------
        mass_kg : float
        centre_m : ndarray, shape (3,)
        inertia_kg_m2 : ndarray, shape (3, 3)
        """
        m_u = self.mass.unsprung_mass_per_corner_kg
        wheel_centres = [
            self.axle(axle).hardpoints["wheel_center"].at(side) for axle, side in CORNERS
        ]
        m_total, c_total = self.mass.total_mass_kg, self.mass.centre_of_mass_m
        m_s = m_total - 4.0 * m_u
        c_s = (m_total * c_total - m_u * np.sum(wheel_centres, axis=0)) / m_s
        inertia_origin = _point_inertia(m_total, c_total) + self.mass.inertia_kg_m2
        for centre in wheel_centres:
            inertia_origin = inertia_origin - _point_inertia(m_u, centre)
        return m_s, c_s, inertia_origin - _point_inertia(m_s, c_s)


def _point_inertia(mass: float, position: np.ndarray) -> np.ndarray:
    """Inertia tensor of a point mass about the origin, kg m^2."""
    r = np.asarray(position, dtype=float)
    return mass * (np.dot(r, r) * np.eye(3) - np.outer(r, r))
