"""The car of the minimum-lap-time problem, as objects that a data file can fill.

A :class:`CarModel` is what :class:`~fsae_mbs.ocp.problem.MinimumLapTimeProblem` solves
for: the double-track car's numbers (:class:`DoubleTrackCar`), its tyre's CasADi forces
(:class:`TyreForces`, e.g. :class:`Pac2002Forces`), one suspension meta-model per axle
(:class:`~fsae_mbs.ocp.metamodel.AxleMetaModel`: ride height and roll as quadratics in the
axle's loads and spring or heave-spring stiffness) and an aero map
(:class:`~fsae_mbs.ocp.aero.AeroMap`: coefficient-areas against ride heights and
attitude). None of them needs a :class:`~fsae_mbs.vehicle.Vehicle`: another car (one
described without hardpoints, with its own tyre type and a heave-spring meta-model given
by its coefficients) is built from its numbers. :func:`car_from_vehicle` is the factory of
the FSAE car: the numbers from the vehicle data, the meta-models fitted to the
kinematics, the map from ``<vehicle dir>/aero_map.toml``.

Frame ISO 8855, origin at the centre of mass; SI throughout.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from fsae_mbs.errors import InputError
from fsae_mbs.lapsim.car import Drive
from fsae_mbs.lapsim.suspension import SuspensionSummary
from fsae_mbs.ocp.aero import load_aero_map
from fsae_mbs.ocp.metamodel import fit_axle_metamodel
from fsae_mbs.tyre.axes import inclination_from_camber
from fsae_mbs.units import G
from fsae_mbs.vehicle import CORNERS

DRIVE_SMOOTHING_M_PER_S = 0.5  #: width of the smoothing of the drive tables over speed, m/s
#: Width of the smooth drive/brake switch, N (``sqrt(fx^2 + eps^2)``, ocp/model.py): the
#: published F1 car's. Its Catalunya solve at 500 points took 223 iterations at 10 N and
#: 355 at 30 N (with laps 70 ms faster), over that case's 15 s budget.
SPLIT_SMOOTHING_N = 10.0
#: The FSAE car's switch width, N. At 10 N, IPOPT crawled for some 180 iterations where
#: the force crosses zero between braking and driving (its curvature there is 1 / (2 eps)).
#: Measured at 1 m (iterations, 10 N -> 30 N): FSG racing line 260 -> 143, centreline
#: 348 -> 241, autocross 192 -> 116 and its centreline 374 -> 261; FSG at 0.5 m 654 -> 112
#: and 2 m 101 -> 87, the autocross at 2 m 588 -> 129, a parameter case 286 -> 102, ride
#: heights and springs free 169 -> 210. The laps moved by +0.7, +2.0, +1.2, -19, +22,
#: +0.8, -5.3, -14 and +0.7 ms. 15 N of drive and 15 N of brake at once at fx = 0 cost the
#: car nothing measurable.
FSAE_SPLIT_SMOOTHING_N = 30.0
CORNER_KEYS = ("fl", "fr", "rl", "rr")
AXLES = ("front", "rear")


class TyreForces(Protocol):
    """What the OCP needs of a tyre type: its forces as CasADi expressions, and a road."""

    def forces(self, fz, kappa, alpha, inclination, speed, pressure):
        """``(fx, fy)`` in ISO-W wheel axes, N, at normal load (N), slip ratio, slip angle
        (rad), inclination (rad), wheel-centre speed (m/s) and inflation pressure (Pa)."""

    def with_road_friction(self, factor: float) -> TyreForces:
        """The same tyre on a road of ``factor`` times its test surface's friction."""

    @property
    def ranges(self) -> dict[str, tuple[float, float]]:
        """Validity ranges: at least ``"fz"`` (N) and ``"kappa"`` (slip ratio), the bounds
        of the normal loads and slip ratios of the problem."""


@dataclass(frozen=True)
class Pac2002Forces:
    """:class:`TyreForces` of a PAC2002 / MF 6.1 tyre (:mod:`fsae_mbs.tyre.casadi_pac2002`).

    Attributes
    ----------
    tyre : Pac2002Tyre
    """

    tyre: object

    def forces(self, fz, kappa, alpha, inclination, speed, pressure):
        from fsae_mbs.tyre.casadi_pac2002 import combined_forces  # lazy: casadi

        return combined_forces(
            self.tyre.coefficients,
            fz,
            kappa,
            alpha,
            inclination,
            speed,
            pressure=pressure,
            mf61=self.tyre.fittyp == 61,
            mirrored=self.tyre.mirrored,
        )

    def with_road_friction(self, factor: float) -> Pac2002Forces:
        return Pac2002Forces(self.tyre.with_road_friction(factor))

    @property
    def ranges(self) -> dict[str, tuple[float, float]]:
        return self.tyre.ranges


@dataclass(frozen=True)
class DoubleTrackCar:
    """The numbers of the vehicle the OCP model uses (SI; origin at the centre of mass).

    Attributes
    ----------
    mass_kg, yaw_inertia_kg_m2 : float
    cg_height_m : float
        Centre-of-mass height above the ground, m.
    x_front_m, x_rear_m : float
        Axle positions from the centre of mass (front > 0, rear < 0), m.
    half_track_front_m, half_track_rear_m : float
    half_width_m : float
        Half the car's overall width (wheel centre plus half a tyre), m.
    wheel_radius_m : float
        Loaded tyre radius at the static load (brake torque to force), m.
    brake_balance_front : float
        Share of the brake force on the front axle, 0-1.
    max_brake_force_n : float
        Full-pedal brake force at the ground, all four wheels, N.
    drive_speeds_m_per_s, drive_forces_n : ndarray
        Full-throttle tractive force at the rear wheels against speed (the lap room's
        :class:`~fsae_mbs.lapsim.car.Drive`: gear by the upshift rule, clutch
        slip below the launch speed), smoothed over :data:`DRIVE_SMOOTHING_M_PER_S`.
    rotating_front_kg, rotating_driven_kg : ndarray
        Equivalent translational masses of the spinning parts against the same speeds:
        front wheels, and rear wheels plus the engine through the gear engaged (``Drive.
        rotating_masses_kg``), smoothed likewise, kg.
    max_steer_rad : float
        Largest front road-wheel angle, rad.
    rolling_resistance : float
        QSY1 of the tyre: rolling-resistance force / normal load, -.
    toe_rad : dict
        Static toe of each corner (positive toe-in), rad.
    inclination_rad : dict
        ISO-W inclination of each corner from the static camber, rad.
    pressure_front_pa, pressure_rear_pa : float
        Tyre inflation pressures, Pa.
    air_density_kg_per_m3, gravity_m_per_s2 : float
    min_speed_m_per_s, max_speed_m_per_s : float
        The speed range the car is solved in (``OcpSettings`` may narrow it), m/s.
    max_wheel_load_n : float, optional
        Upper bound of a normal load, N; default 1.5 times the static weight (the FSAE
        car's tyre range caps it below that).
    axle_geometry : dict, optional
        ``{"front": AxleGeometry, "rear": AxleGeometry}``: roll centres and camber curves
        (the FSAE car's, from the kinematics); None for a car without them (static
        camber, the whole lateral transfer through the springs).
    drive_split_smoothing_n : float
        Width eps of the smooth switch between drive and brake force (a numerical
        setting of the OCP, not car data: :mod:`~fsae_mbs.ocp.model`), N; default
        :data:`SPLIT_SMOOTHING_N`, the FSAE car :data:`FSAE_SPLIT_SMOOTHING_N`.
    """

    mass_kg: float
    yaw_inertia_kg_m2: float
    cg_height_m: float
    x_front_m: float
    x_rear_m: float
    half_track_front_m: float
    half_track_rear_m: float
    half_width_m: float
    wheel_radius_m: float
    brake_balance_front: float
    max_brake_force_n: float
    drive_speeds_m_per_s: np.ndarray
    drive_forces_n: np.ndarray
    rotating_front_kg: np.ndarray
    rotating_driven_kg: np.ndarray
    max_steer_rad: float
    rolling_resistance: float
    toe_rad: dict
    inclination_rad: dict
    pressure_front_pa: float
    pressure_rear_pa: float
    air_density_kg_per_m3: float
    gravity_m_per_s2: float = G
    min_speed_m_per_s: float = 2.0
    max_speed_m_per_s: float = 45.0
    max_wheel_load_n: float | None = None
    axle_geometry: dict | None = field(default=None, repr=False)
    drive_split_smoothing_n: float = SPLIT_SMOOTHING_N

    @classmethod
    def from_vehicle(cls, vehicle, tyre, geometry: bool = True) -> DoubleTrackCar:
        """The numbers of an FSAE :class:`~fsae_mbs.vehicle.Vehicle` and its PAC2002 tyre
        (``tyre.width``, ``QSY1``): hardpoints give the wheel radius and the steer limit,
        the powertrain the drive tables; with ``geometry`` the roll centres and camber
        curves of the quasi-static lap's suspension summary (:func:`axle_geometry`)."""
        setup = vehicle.setup
        x_cg, _, z_cg = (float(v) for v in vehicle.mass.centre_of_mass_m)
        radius = float(vehicle.rear.hardpoints["wheel_center"].position[2])  # loaded radius
        speeds, force, front, driven = _drive_tables(vehicle, radius)
        toe, inclination = {}, {}
        for code, (axle, side) in zip(CORNER_KEYS, _corners(), strict=True):
            settings = setup.axle(axle)
            toe[code] = settings.static_toe_rad
            inclination[code] = inclination_from_camber(settings.static_camber_rad, side)
        return cls(
            mass_kg=vehicle.mass.total_mass_kg,
            yaw_inertia_kg_m2=float(vehicle.mass.inertia_kg_m2[2, 2]),
            cg_height_m=z_cg,
            x_front_m=vehicle.front.axle_x_m - x_cg,
            x_rear_m=vehicle.rear.axle_x_m - x_cg,
            half_track_front_m=0.5 * vehicle.front.track_m,
            half_track_rear_m=0.5 * vehicle.rear.track_m,
            half_width_m=0.5 * max(vehicle.front.track_m, vehicle.rear.track_m) + 0.5 * tyre.width,
            wheel_radius_m=radius,
            brake_balance_front=setup.brake_balance_front,
            max_brake_force_n=vehicle.brakes.max_total_torque_nm / radius,
            drive_speeds_m_per_s=speeds,
            drive_forces_n=force,
            rotating_front_kg=front,
            rotating_driven_kg=driven,
            max_steer_rad=max_steer_angle(vehicle),
            rolling_resistance=float(tyre.coefficients["QSY1"]),
            toe_rad=toe,
            inclination_rad=inclination,
            pressure_front_pa=setup.front.tyre_pressure_pa,
            pressure_rear_pa=setup.rear.tyre_pressure_pa,
            air_density_kg_per_m3=vehicle.aero.air_density_kg_per_m3,
            axle_geometry=axle_geometry(vehicle) if geometry else None,
            drive_split_smoothing_n=FSAE_SPLIT_SMOOTHING_N,
        )

    def corner_position(self, code: str) -> tuple[float, float]:
        """Contact-patch position ``(x, y)`` of a corner from the centre of mass, m."""
        front = code[0] == "f"
        x = self.x_front_m if front else self.x_rear_m
        half = self.half_track_front_m if front else self.half_track_rear_m
        return x, half if code[1] == "l" else -half


@dataclass(frozen=True)
class AxleGeometry:
    """Roll centre and camber curves of one axle (ISO 8855; camber in the car's
    convention, positive top outboard), as the quasi-static lap uses them.

    Attributes
    ----------
    roll_centre_height_m : float
    track_m : float
    sprung_share_kg : float
        The axle's share of the car's mass (static weight split), kg: the geometric
        transfer is ``sprung_share_kg a_y h_rc / track``.
    static_axle_load_n : float
    wheel_rate_n_per_m : float
        One wheel's spring rate at the wheel: travel = load change / (2 rate).
    bump_camber : tuple of float
        Polynomial (highest power first) of a wheel's camber change against its travel
        (m, + bump), rad.
    roll_camber_left : tuple of float
        Polynomial of the left wheel's camber change against body roll (rad, + right side
        down), rad; the right wheel's is the same at minus the roll.
    """

    roll_centre_height_m: float
    track_m: float
    sprung_share_kg: float
    static_axle_load_n: float
    wheel_rate_n_per_m: float
    bump_camber: tuple
    roll_camber_left: tuple

    def geometric_transfer_n(self, lateral_acceleration):
        """Load moved to the outer (right for a_y > 0) wheel through the roll centre, N."""
        return (
            self.sprung_share_kg * lateral_acceleration * self.roll_centre_height_m / self.track_m
        )

    def camber_change(self, side: str, axle_load_n, roll_rad):
        """Camber change of the wheel on ``side`` (car convention), rad."""
        travel = (axle_load_n - self.static_axle_load_n) / (2.0 * self.wheel_rate_n_per_m)
        mirror = 1.0 if side == "left" else -1.0
        return _horner(self.bump_camber, travel) + _horner(self.roll_camber_left, mirror * roll_rad)


CAMBER_FIT_DEGREE = 3  #: degree of the polynomials through the kinematic camber curves


def _horner(coefficients, x):
    value = 0.0
    for c in coefficients:
        value = value * x + float(c)
    return value


def axle_geometry(vehicle, summary=None) -> dict:
    """:class:`AxleGeometry` of both axles from the quasi-static lap's suspension summary
    (:class:`~fsae_mbs.lapsim.suspension.SuspensionSummary`: one physics in both layers)."""
    summary = summary or SuspensionSummary.from_vehicle(vehicle)
    x_cg = float(vehicle.mass.centre_of_mass_m[0])
    wheelbase = vehicle.front.axle_x_m - vehicle.rear.axle_x_m
    mass = vehicle.mass.total_mass_kg
    shares = {
        "front": (x_cg - vehicle.rear.axle_x_m) / wheelbase,
        "rear": (vehicle.front.axle_x_m - x_cg) / wheelbase,
    }
    out = {}
    for axle in AXLES:
        axle_summary = summary.axle(axle)
        out[axle] = AxleGeometry(
            roll_centre_height_m=axle_summary.roll_centre_height_m,
            track_m=axle_summary.track_m,
            sprung_share_kg=mass * shares[axle],
            static_axle_load_n=mass * G * shares[axle],
            wheel_rate_n_per_m=axle_summary.wheel_rate_n_per_m,
            bump_camber=tuple(
                np.polyfit(
                    axle_summary.bump_travel_m,
                    axle_summary.bump_camber_change_rad,
                    CAMBER_FIT_DEGREE,
                )
            ),
            roll_camber_left=tuple(
                np.polyfit(
                    axle_summary.roll_angle_rad,
                    axle_summary.roll_camber_change_left_rad,
                    CAMBER_FIT_DEGREE,
                )
            ),
        )
    return out


def _corners():
    return CORNERS


def _drive_tables(vehicle, radius_m: float):
    """Speeds, drive force and rotating masses of the lap room's drive model, smoothed.

    The gear steps make the tables piecewise; a Gaussian average over
    :data:`DRIVE_SMOOTHING_M_PER_S` makes them smooth enough for a cubic B-spline (no
    ringing at the steps), which IPOPT needs twice differentiable.
    """
    drive = Drive(vehicle.powertrain, radius_m, vehicle.mass.wheel_spin_inertia_kg_m2)
    fine = np.arange(-10.0, 60.0, 0.05)
    speeds = np.arange(0.0, 50.01, 0.5)
    kernel = np.exp(-0.5 * ((speeds[:, None] - fine[None, :]) / DRIVE_SMOOTHING_M_PER_S) ** 2)
    kernel /= kernel.sum(axis=1, keepdims=True)
    clipped = np.clip(fine, 0.0, None)
    front, driven = drive.rotating_masses_kg(clipped)
    return speeds, kernel @ drive.force_n(clipped), kernel @ front, kernel @ driven


def max_steer_angle(vehicle) -> float:
    """Front road-wheel angle at full rack travel, rad (small-angle steering-arm estimate).

    The steering arm is the longitudinal distance from the wheel centre to the outer
    tie-rod point; rack travel over arm is the road-wheel angle, capped by the
    steering-wheel limit times the same ratio.
    """
    points = vehicle.front.points("right")
    arm = abs(float(points["tierod_outer"][0] - points["wheel_center"][0]))
    steering = vehicle.steering
    by_rack = steering.rack_travel_limit_m / arm
    by_wheel = (
        steering.steering_wheel_limit_rad * steering.rack_travel_per_steering_wheel_m_per_rad / arm
    )
    return float(min(by_rack, by_wheel))


@dataclass(frozen=True)
class CarModel:
    """Everything the minimum-lap-time problem knows of a car.

    Attributes
    ----------
    name, setup_name : str
    car : DoubleTrackCar
    tyre : TyreForces
        On the tyre's test surface; :attr:`road_friction` is applied by :meth:`road_tyre`.
    metamodels : mapping
        ``{"front": AxleMetaModel, "rear": AxleMetaModel}``.
    aero_map : AeroMap
    road_friction : float
        Road friction relative to the tyre's test surface.
    vehicle : Vehicle, optional
        The FSAE vehicle it came from (the quasi-static lap of the default initial guess,
        and the hashes of an outcome); None for a car given as data.
    """

    name: str
    car: DoubleTrackCar
    tyre: TyreForces
    metamodels: Mapping = field(repr=False)
    aero_map: object = field(repr=False)
    road_friction: float = 1.0
    setup_name: str = ""
    vehicle: object = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        missing = [axle for axle in AXLES if axle not in self.metamodels]
        if missing:
            raise InputError(f"no suspension meta-model for the {' and '.join(missing)} axle")
        if not self.road_friction > 0.0:
            raise InputError(f"must be > 0, got {self.road_friction!r}", key="road_friction")

    def on_road(self, road_friction: float | None) -> CarModel:
        """The same car on another road (None: this one)."""
        if road_friction is None:
            return self
        vehicle = self.vehicle.on_road(road_friction) if self.vehicle is not None else None
        return dataclasses.replace(self, road_friction=float(road_friction), vehicle=vehicle)

    def road_tyre(self) -> TyreForces:
        """The tyre on this car's road."""
        return self.tyre.with_road_friction(self.road_friction)


def car_from_vehicle(
    vehicle, road_friction=None, metamodels=None, aero_map=None, geometry: bool = True
) -> CarModel:
    """The :class:`CarModel` of an FSAE :class:`~fsae_mbs.vehicle.Vehicle` at its set-up.

    Parameters
    ----------
    vehicle : Vehicle
        Its tyre is ``vehicle.tyre`` (PAC2002).
    road_friction : float, optional
        Default the vehicle's road (``vehicle.road_friction``).
    metamodels : mapping, optional
        Default fitted here to the kinematics (:func:`fit_metamodels`, a few seconds).
    aero_map : AeroMap, optional
        Default ``<vehicle dir>/aero_map.toml``.
    geometry : bool
        Camber with roll and travel and the roll-centre (geometric) load transfer, as in
        the quasi-static lap (default); False keeps the static camber and sends all the
        transfer through the springs. The camber-sensitive tyre makes the difference:
        cornering, the outer wheels lean 2.5-3 deg out and lose about 5 % of their peak,
        so without it the OCP car corners on grip the quasi-static car has not (FSG
        centreline, 2 m: 3.6 % apart without, 2.5 % with; docs/validation.md).
    """
    vehicle = vehicle.on_road(road_friction)
    tyre = Pac2002Forces(vehicle.tyre)
    road_tyre = vehicle.tyre.with_road_friction(vehicle.road_friction)
    return CarModel(
        name=vehicle.name,
        car=DoubleTrackCar.from_vehicle(vehicle, road_tyre, geometry),
        tyre=tyre,
        metamodels=dict(metamodels) if metamodels is not None else fit_metamodels(vehicle),
        aero_map=aero_map or load_aero_map(vehicle),
        road_friction=vehicle.road_friction,
        setup_name=vehicle.setup.name,
        vehicle=vehicle,
    )


def fit_metamodels(vehicle, **options) -> dict:
    """Fit the suspension meta-models of both axles (see :mod:`~fsae_mbs.ocp.metamodel`)."""
    return {axle: fit_axle_metamodel(vehicle, axle, **options) for axle in AXLES}
