"""The :class:`~fsae_mbs.ocp.car.CarModel` of a car given as data (``template = "double_track"``).

:func:`car_from_double_track` turns a :class:`~fsae_mbs.vehicle.double_track.DoubleTrackVehicle`
into the OCP's car: its numbers, its :class:`SimplePacejkaForces` tyre, and either

- the plain car: constant downforce and drag (ClA at the centre of pressure, CdA at the
  centre of mass), no ride-height change, and a roll-balance meta-model
  (:func:`roll_balance_metamodels`) that shares the lateral load transfer between the
  axles by the car's roll balance; or
- a published heave-spring case (:class:`~fsae_mbs.vehicle.double_track.HeaveSpringCase`): its
  heave-spring meta-model and ride-height aero map, turned from the source's SAE axes
  (z down, loads negative, mm) into ISO 8855 and SI (:func:`heave_case_metamodels`,
  :func:`heave_case_aero_map`), with the case's free-parameter bounds
  (:func:`heave_case_bounds`).

Frame ISO 8855 (x forward, y left, z up), origin at the centre of mass; SI.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fsae_mbs.ocp.aero import AeroMap, CoefficientMap
from fsae_mbs.ocp.car import CarModel, DoubleTrackCar
from fsae_mbs.ocp.metamodel import AxleMetaModel, QuadraticFit
from fsae_mbs.ocp.settings import StaticParameterBounds
from fsae_mbs.units import MM

#: Roll per kN of left-right load difference of the roll-balance meta-model at a share of
#: 1 (its value does not matter: only the ratio of the axles' rolls does), rad/kN.
ROLL_PER_KN = 0.01
#: Speeds of the constant-power drive table, m/s (from 5 m/s: P/v stays finite).
DRIVE_SPEEDS_M_PER_S = np.arange(5.0, 121.0, 1.0)
#: Design clearance of a car without a ride-height bound (the bound is never active), m.
UNBOUNDED_DROP_M = 1.0
#: Axle of each meta-model row of the case file.
CASE_ROWS = {"front": ("h_f", "phi_f"), "rear": ("h_r", "phi_r")}
#: Terms of the quadratic whose sign flips with the loads' sign (SAE -> ISO).
LOAD_ODD_TERMS = (1, 2, 6, 8)  # Fl, Fr, Fl*K, Fr*K


#: Floor of the normalised slip magnitude in the OCP's tyre forces, -: the tyre's own
#: floor (1e-6) makes the second derivatives at zero slip about 1e6 (IPOPT then needs
#: hundreds of iterations on Catalunya); at 1e-3 (a slip angle of about 1e-4 rad) the
#: forces are the same to 1e-6 of the peak beyond a slip of 0.01 of the peak's.
SLIP_FLOOR = 1.0e-3


@dataclass(frozen=True)
class SimplePacejkaForces:
    """:class:`~fsae_mbs.ocp.car.TyreForces` of a
    :class:`~fsae_mbs.tyre.simple_pacejka.SimplePacejkaTyre` (no camber, speed or
    pressure terms: those inputs are ignored).

    The tyre's equations (:meth:`SimplePacejkaTyre.forces`) with the slip magnitude
    floored at :data:`SLIP_FLOOR` instead of the tyre's own ``RHO_FLOOR``.
    """

    tyre: object

    def forces(self, fz, kappa, alpha, inclination, speed, pressure):
        import casadi as ca  # lazy: casadi

        from fsae_mbs.tyre.casadi_pac2002 import CASADI  # lazy: casadi

        tyre = self.tyre
        peak = tyre.peaks(fz, CASADI)
        kappa_n, alpha_n = kappa / peak.kappa_max, alpha / peak.alpha_max
        rho = ca.sqrt(kappa_n**2 + alpha_n**2 + SLIP_FLOOR**2)
        sx = math.pi / (2.0 * math.atan(tyre.shape_x))
        sy = math.pi / (2.0 * math.atan(tyre.shape_y))
        mu_x = peak.mu_x * ca.sin(tyre.shape_x * ca.atan(sx * rho))
        mu_y = peak.mu_y * ca.sin(tyre.shape_y * ca.atan(sy * rho))
        return mu_x * fz * kappa_n / rho, -mu_y * fz * alpha_n / rho

    def with_road_friction(self, factor: float) -> SimplePacejkaForces:
        return SimplePacejkaForces(self.tyre.with_road_friction(factor))

    @property
    def ranges(self) -> dict[str, tuple[float, float]]:
        """Loads from 0 to five times the upper reference load; slip ratios within +-1."""
        return {"fz": (0.0, 5.0 * self.tyre.fz2_n), "kappa": (-1.0, 1.0)}


def double_track_car(vehicle) -> DoubleTrackCar:
    """The OCP's numbers of a :class:`~fsae_mbs.vehicle.double_track.DoubleTrackVehicle`.

    The path bound is on the centre of mass (the car's half width is not taken off the
    track), the drive is ``P / v`` at the rear wheels, no spinning parts, no toe, camber
    or rolling resistance (the published model has none).
    """
    radius = vehicle.tyre.radius_m
    speeds = DRIVE_SPEEDS_M_PER_S
    weight = vehicle.mass_kg * 9.81
    top_downforce = (
        0.5
        * vehicle.air_density_kg_per_m3
        * vehicle.reference_area_m2
        * abs(vehicle.lift_coefficient)
        * vehicle.max_speed_m_per_s**2
    )
    zeros = np.zeros_like(speeds)
    return DoubleTrackCar(
        mass_kg=vehicle.mass_kg,
        yaw_inertia_kg_m2=vehicle.yaw_inertia_kg_m2,
        cg_height_m=vehicle.cg_height_m,
        x_front_m=vehicle.cg_to_front_axle_m,
        x_rear_m=-vehicle.cg_to_rear_axle_m,
        half_track_front_m=0.5 * vehicle.front_track_m,
        half_track_rear_m=0.5 * vehicle.rear_track_m,
        half_width_m=0.0,
        wheel_radius_m=radius,
        brake_balance_front=vehicle.brake_front_share,
        max_brake_force_n=2.0 * vehicle.max_brake_torque_per_axle_nm / radius,
        drive_speeds_m_per_s=speeds,
        drive_forces_n=vehicle.max_power_w / speeds,
        rotating_front_kg=zeros,
        rotating_driven_kg=zeros,
        max_steer_rad=vehicle.max_steer_rad,
        rolling_resistance=0.0,
        toe_rad=dict.fromkeys(("fl", "fr", "rl", "rr"), 0.0),
        inclination_rad=dict.fromkeys(("fl", "fr", "rl", "rr"), 0.0),
        pressure_front_pa=1.0e5,
        pressure_rear_pa=1.0e5,
        air_density_kg_per_m3=vehicle.air_density_kg_per_m3,
        min_speed_m_per_s=vehicle.min_speed_m_per_s,
        max_speed_m_per_s=vehicle.max_speed_m_per_s,
        max_wheel_load_n=weight + top_downforce,
    )


def _fit(coefficients) -> QuadraticFit:
    return QuadraticFit(np.asarray(coefficients, dtype=float), 0.0, 0.0)


def roll_balance_metamodels(roll_balance_front: float) -> dict:
    """Meta-models that share the lateral load transfer by the roll balance.

    Each axle's roll is ``ROLL_PER_KN (Fr - Fl) / share`` (kN) with the front's share the
    roll balance and the rear's the rest; the OCP's equal-roll constraint then puts
    ``roll_balance_front`` of the transfer on the front axle. Ride heights do not change.
    """
    models = {}
    for axle, share in (("front", roll_balance_front), ("rear", 1.0 - roll_balance_front)):
        roll = np.zeros(10)
        roll[1], roll[2] = -ROLL_PER_KN / share, ROLL_PER_KN / share
        models[axle] = AxleMetaModel(
            axle=axle,
            stiffness="spring",
            baseline_stiffness_n_per_m=0.0,
            ride_height=_fit(np.zeros(10)),
            roll=_fit(roll),
            load_range_n=(0.0, np.inf),
            stiffness_range_n_per_m=(0.0, 0.0),
            samples=0,
        )
    return models


def heave_case_metamodels(case) -> dict:
    """The case's heave-spring meta-models in ISO axes and SI (loads > 0 in N, ride height
    m positive up, roll rad positive right side down; K the heave-stiffness offset, N/m).

    SAE to ISO: the loads change sign (the terms odd in the loads flip), the ride height
    changes sign and goes from mm to m; the roll keeps its sign (positive right side down
    in both frames).
    """
    models = {}
    for axle, (height_row, roll_row) in CASE_ROWS.items():
        flip = np.ones(10)
        flip[list(LOAD_ODD_TERMS)] = -1.0
        models[axle] = AxleMetaModel(
            axle=axle,
            stiffness="heave",
            baseline_stiffness_n_per_m=0.0,
            ride_height=_fit(-MM * flip * case.metamodel[height_row]),
            roll=_fit(flip * case.metamodel[roll_row]),
            load_range_n=(0.0, np.inf),
            stiffness_range_n_per_m=tuple(
                1e3 * v for v in getattr(case, f"heave_stiffness_offset_{axle}_kn_per_m")
            ),
            samples=0,
        )
    return models


def plain_aero_map(vehicle) -> AeroMap:
    """Constant coefficient-areas: ClA split by the centre of pressure, CdA."""
    area = vehicle.reference_area_m2
    lift = vehicle.lift_coefficient * area
    front_share = (vehicle.cg_to_rear_axle_m - vehicle.centre_of_pressure_behind_cg_m) / (
        vehicle.wheelbase_m
    )
    none = (0.0,) * 8
    return AeroMap(
        downforce_front=CoefficientMap(lift * front_share, none),
        downforce_rear=CoefficientMap(lift * (1.0 - front_share), none),
        drag=CoefficientMap(vehicle.drag_coefficient * area, none),
        design_clearance_front_m=UNBOUNDED_DROP_M,
        design_clearance_rear_m=UNBOUNDED_DROP_M,
        minimum_clearance_front_m=0.0,
        minimum_clearance_rear_m=0.0,
        source=vehicle.source_dir / "vehicle.toml",
    )


def heave_case_aero_map(case, reference_area_m2: float) -> AeroMap:
    """The case's ride-height map as coefficient-areas about the static ride heights.

    The source's map is a polynomial in the SAE ride heights ``h`` (m, positive closer to
    the road); the OCP's is in the ISO change from static ``dh`` (positive up), so
    ``h = h_static - dh`` and the polynomial is expanded about the static heights. The
    front ride-height bound becomes the largest fall of the front below static.
    """
    hf = case.static_ride_height_front_mm * MM
    hr = case.static_ride_height_rear_mm * MM
    maps = []
    for column in ("C_Lf", "C_Lr", "C_D"):
        c = {key: 0.0 for key in ("h_f", "h_r", "h_f^2", "h_r^2", "h_f h_r")}
        c.update(case.aero_map[column])
        nominal = (
            c["nominal"]
            + c["h_f"] * hf
            + c["h_r"] * hr
            + c["h_f^2"] * hf**2
            + c["h_r^2"] * hr**2
            + c["h_f h_r"] * hf * hr
        )
        sensitivities = (
            -c["h_f"] - 2.0 * c["h_f^2"] * hf - c["h_f h_r"] * hr,
            -c["h_r"] - 2.0 * c["h_r^2"] * hr - c["h_f h_r"] * hf,
            c["h_f^2"],
            c["h_r^2"],
            c["h_f h_r"],
            c.get("beta^2", 0.0),
            c.get("delta^2", 0.0),
            c.get("phi^2", 0.0),
        )
        maps.append(
            CoefficientMap(
                reference_area_m2 * nominal, tuple(reference_area_m2 * v for v in sensitivities)
            )
        )
    front_drop = (case.front_ride_height_bound_mm - case.static_ride_height_front_mm) * MM
    return AeroMap(
        *maps,
        design_clearance_front_m=front_drop,
        design_clearance_rear_m=UNBOUNDED_DROP_M,
        minimum_clearance_front_m=0.0,
        minimum_clearance_rear_m=0.0,
        source=case.source,
    )


def heave_case_bounds(case):
    """The case's free-parameter bounds (SAE ride-height offsets become ISO: sign flips)."""

    def iso_height(pair):
        low, high = pair
        return (-high * MM, -low * MM)

    return StaticParameterBounds(
        ride_height_front_m=iso_height(case.ride_height_offset_front_mm),
        ride_height_rear_m=iso_height(case.ride_height_offset_rear_mm),
        spring_rate_front_n_per_m=tuple(
            1e3 * v for v in case.heave_stiffness_offset_front_kn_per_m
        ),
        spring_rate_rear_n_per_m=tuple(1e3 * v for v in case.heave_stiffness_offset_rear_kn_per_m),
    )


def car_from_double_track(vehicle, case=None, road_friction: float = 1.0) -> CarModel:
    """The :class:`CarModel` of a double-track car given as data.

    Parameters
    ----------
    vehicle : DoubleTrackVehicle
        From :func:`fsae_mbs.load_vehicle` of a ``template = "double_track"`` folder.
    case : HeaveSpringCase, optional
        A published heave-spring case (:func:`~fsae_mbs.vehicle.double_track.
        load_heave_spring_case`); default the plain car.
    road_friction : float
        Road friction relative to the tyre's data, -.
    """
    if case is None:
        metamodels, aero_map, setup = (
            roll_balance_metamodels(vehicle.roll_balance_front),
            plain_aero_map(vehicle),
            "plain",
        )
    else:
        metamodels = heave_case_metamodels(case)
        aero_map = heave_case_aero_map(case, vehicle.reference_area_m2)
        setup = "heave-spring case"
    return CarModel(
        name=vehicle.name,
        car=double_track_car(vehicle),
        tyre=SimplePacejkaForces(vehicle.tyre),
        metamodels=metamodels,
        aero_map=aero_map,
        road_friction=road_friction,
        setup_name=setup,
    )
