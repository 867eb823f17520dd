"""The quasi-static car: the vehicle data the lap simulation needs, and its wheel loads.

Frame: ISO 8855 vehicle axes (x forward, y left, z up); accelerations ``ax`` (forward)
and ``ay`` (left, so a left turn has ``ay > 0``) of the centre of mass; body roll positive
about +x (right side down, as in a left turn). Camber follows the car's convention
(positive with the wheel top outboard, set-up files likewise); the tyre receives the ISO
inclination from :func:`fsae_mbs.tyre.axes.inclination_from_camber`.

Load transfer (docs/procedures.md, "Quasi-static lap simulation"), per axle of track t:
geometric ``m ay (share) h_rc / t`` through the roll centre, elastic
``(K_axle / K_total) m ay (h_cg - h_roll_axis) / t`` through the springs and anti-roll
bars, longitudinal ``(m ax h_cg + D h_drag) / L``, aerodynamic downforce split by the
centre of pressure. Lateral transfer saturates when an inner wheel lifts.

Wheel camber = set-up static camber + camber change with wheel travel (heave and pitch
from downforce and longitudinal transfer, through the wheel rate) + camber change with
body roll (roll angle = roll moment / total roll stiffness), both from the kinematics.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from fsae_mbs.errors import InputError
from fsae_mbs.lapsim.suspension import SuspensionSummary
from fsae_mbs.units import RPM, G
from fsae_mbs.vehicle import CORNERS, Aero, Brakes, Powertrain, Vehicle


@dataclass(frozen=True, eq=False)
class Drive:
    """Full-throttle drive force at the rear wheels against road speed.

    Gear choice follows the car's upshift rule: the lowest gear whose engine speed is
    below ``upshift_speed_rpm`` (top gear above that). The engine turns with the wheels,
    except in first gear below the launch speed, where the clutch slips with the engine held
    at ``launch_speed_rpm`` (as the events' driver launches). The clutch dump of a standing
    start, with the energy of the engine's flywheel, is modelled by the lap simulation
    (:func:`fsae_mbs.lapsim.lap.simulate_lap`, ``launch``).

    Rotating inertia: the wheels' spin inertia and the engine's (reflected through the
    gear ratio squared and the driveline efficiency; none while the clutch slips) act as
    extra mass in acceleration (:meth:`rotating_masses_kg`).

    Attributes
    ----------
    powertrain : Powertrain
    wheel_radius_m : float
        Rolling radius of the driven wheels, m.
    wheel_inertia_kg_m2 : float
        Spin inertia of one wheel assembly, kg m^2.
    """

    powertrain: Powertrain
    wheel_radius_m: float
    wheel_inertia_kg_m2: float = 0.0

    @property
    def ratios(self) -> np.ndarray:
        """Overall ratio (crank / wheel speed) of each gear, first to top."""
        pt = self.powertrain
        return np.array([pt.overall_ratio(g + 1) for g in range(len(pt.gear_ratios))])

    def gear(self, speed_m_per_s) -> np.ndarray:
        """Gear engaged at road speed (1-based), -."""
        rpm = self._wheel_side_rpm(np.asarray(speed_m_per_s, float)[..., None], self.ratios)
        fits = rpm <= self.powertrain.upshift_speed_rpm
        first_fit = np.where(fits.any(axis=-1), np.argmax(fits, axis=-1), len(self.ratios) - 1)
        return first_fit + 1

    def engine_speed_rpm(self, speed_m_per_s) -> np.ndarray:
        """Engine speed, rev/min: from the wheels in the gear engaged; the launch speed
        while the clutch slips in first gear; never below idle."""
        pt = self.powertrain
        v = np.asarray(speed_m_per_s, float)
        gear = self.gear(v)
        rpm = self._wheel_side_rpm(v, self.ratios[gear - 1])
        floor = np.where(gear == 1, max(pt.launch_speed_rpm, pt.idle_speed_rpm), pt.idle_speed_rpm)
        return np.maximum(rpm, floor)

    def force_n(self, speed_m_per_s) -> np.ndarray:
        """Full-load driving force of both rear wheels together, N (0 beyond the limiter)."""
        pt = self.powertrain
        v = np.asarray(speed_m_per_s, float)
        ratio = self.ratios[self.gear(v) - 1]
        wheel_rpm = self._wheel_side_rpm(v, ratio)
        engine_rpm = self.engine_speed_rpm(v)
        torque = np.minimum(pt.full_load_torque_nm(engine_rpm), pt.clutch_capacity_nm)
        torque = np.where(wheel_rpm > pt.limiter_speed_rpm, 0.0, torque)
        return torque * ratio * pt.driveline_efficiency / self.wheel_radius_m

    def rotating_masses_kg(self, speed_m_per_s) -> tuple[np.ndarray, np.ndarray]:
        """Equivalent translational masses of the spinning parts, kg.

        Returns
        -------
        front_wheels : ndarray
            ``2 J_wheel / r^2``: spun up by the front tyres' force.
        driven : ndarray
            ``2 J_wheel / r^2 + eta J_engine ratio^2 / r^2``: spun up by the engine (the
            engine part is zero while the clutch slips).
        """
        pt = self.powertrain
        v = np.asarray(speed_m_per_s, float)
        ratio = self.ratios[self.gear(v) - 1]
        slipping = self._wheel_side_rpm(v, ratio) < self.engine_speed_rpm(v)
        r2 = self.wheel_radius_m**2
        engine = pt.driveline_efficiency * pt.engine_inertia_kg_m2 * ratio**2 / r2
        wheels = np.full(v.shape, 2.0 * self.wheel_inertia_kg_m2 / r2)
        return wheels, wheels + np.where(slipping, 0.0, engine)

    def _wheel_side_rpm(self, speed, ratio):
        return speed / self.wheel_radius_m * ratio / RPM

    @property
    def top_gear_limiter_speed_m_per_s(self) -> float:
        """Road speed at the limiter in top gear, m/s."""
        pt = self.powertrain
        return (
            pt.limiter_speed_rpm * RPM * self.wheel_radius_m / pt.overall_ratio(len(pt.gear_ratios))
        )


# -- the car -----------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class QuasiStaticCar:
    """The car as the quasi-static lap model sees it.

    Build it with :meth:`from_vehicle`; tests may build one directly.

    Attributes
    ----------
    name : str
    mass_kg : float
        Total mass with driver, kg.
    cg_height_m : float
        Centre-of-mass height, m.
    cg_to_front_m, cg_to_rear_m : float
        Horizontal distances from the centre of mass to the front and rear axles, m.
    suspension : SuspensionSummary
    aero : Aero
    drive : Drive
    brakes : Brakes
    brake_balance_front : float
        Share of the brake force on the front axle, 0-1.
    tyres : dict
        Corner ``(axle, side)`` -> tyre object (road friction applied).
    tyre_pressure_pa : dict
        Axle -> inflation pressure, Pa (None: the tyre's default).
    road_friction : float
        Road friction scale already applied to the tyres, -.
    differential : str
        ``"spool"``, ``"limited_slip"`` or ``"open"``.
    differential_bias_ratio : float
        Largest torque ratio between the rear wheels of a limited-slip differential, -.
    gravity : float
        m/s^2.
    """

    name: str
    mass_kg: float
    cg_height_m: float
    cg_to_front_m: float
    cg_to_rear_m: float
    suspension: SuspensionSummary
    aero: Aero
    drive: Drive
    brakes: Brakes
    brake_balance_front: float
    tyres: dict
    tyre_pressure_pa: dict
    road_friction: float = 1.0
    differential: str = "limited_slip"
    differential_bias_ratio: float = 2.5
    gravity: float = G
    notes: dict = field(default_factory=dict)

    # -- construction -------------------------------------------------------------------
    @classmethod
    def from_vehicle(
        cls,
        vehicle: Vehicle,
        road_friction: float | None = None,
        tyre=None,
        suspension: SuspensionSummary | None = None,
    ) -> QuasiStaticCar:
        """The lap model of ``vehicle`` with its set-up.

        Parameters
        ----------
        vehicle : Vehicle
        road_friction : float, optional
            Road friction scale (1.0 the tyre's test surface), applied through the tyre's
            friction scalings; default the vehicle's road (``vehicle.road_friction``).
        tyre : object, optional
            A tyre with ``evaluate`` for all four wheels (default: the vehicle's PAC2002
            file, mounted per side with ``for_side``).
        suspension : SuspensionSummary, optional
            Default: from the kinematics of ``vehicle``.
        """
        if road_friction is None:
            road_friction = vehicle.road_friction
        if not (road_friction > 0.0 and math.isfinite(road_friction)):
            raise InputError(
                f"road friction must be positive, got {road_friction}", key="road_friction"
            )
        if tyre is None:
            tyre = vehicle.tyre
        tyres = _mounted_tyres(tyre, road_friction)
        x_cg, _, z_cg = (float(v) for v in vehicle.mass.centre_of_mass_m)
        radius = float(vehicle.rear.hardpoints["wheel_center"].position[2])
        pt = vehicle.powertrain
        return cls(
            name=vehicle.name,
            mass_kg=vehicle.mass.total_mass_kg,
            cg_height_m=z_cg,
            cg_to_front_m=vehicle.front.axle_x_m - x_cg,
            cg_to_rear_m=x_cg - vehicle.rear.axle_x_m,
            suspension=suspension or SuspensionSummary.from_vehicle(vehicle),
            aero=vehicle.aero,
            drive=Drive(pt, radius, vehicle.mass.wheel_spin_inertia_kg_m2),
            brakes=vehicle.brakes,
            brake_balance_front=vehicle.setup.brake_balance_front,
            tyres=tyres,
            tyre_pressure_pa={a: vehicle.setup.axle(a).tyre_pressure_pa for a in ("front", "rear")},
            road_friction=road_friction,
            differential=pt.differential,
            differential_bias_ratio=pt.differential_bias_ratio,
            notes={"setup": vehicle.setup.name},
        )

    # -- geometry -----------------------------------------------------------------------
    @property
    def wheelbase_m(self) -> float:
        """Wheelbase, m."""
        return self.cg_to_front_m + self.cg_to_rear_m

    @property
    def weight_n(self) -> float:
        """m g, N."""
        return self.mass_kg * self.gravity

    @property
    def front_weight_fraction(self) -> float:
        """Share of the static weight on the front axle (b / L), -."""
        return self.cg_to_rear_m / self.wheelbase_m

    def static_axle_loads_n(self) -> dict[str, float]:
        """Static axle loads, N."""
        front = self.weight_n * self.front_weight_fraction
        return {"front": front, "rear": self.weight_n - front}

    # -- forces -------------------------------------------------------------------------
    def drag_n(self, speed) -> np.ndarray:
        """Aerodynamic drag, N."""
        return self.aero.drag_n(np.asarray(speed, float))

    def rolling_resistance_n(self, speed) -> np.ndarray:
        """Rolling resistance of the four tyres, N (from the tyre's QSY terms, if any).

        ``R0 / r (QSY1 + QSY3 |v/V0| + QSY4 (v/V0)^4)`` times the total load.
        """
        terms = getattr(self.tyres[CORNERS[0]], "rolling_resistance", None)
        v = np.asarray(speed, float)
        if terms is None:
            return np.zeros_like(v)
        ratio = np.abs(v / terms.reference_speed)
        coefficient = terms.coefficient + terms.speed_term * ratio + terms.speed4_term * ratio**4
        r0 = getattr(self.tyres[CORNERS[0]], "unloaded_radius", self.drive.wheel_radius_m)
        load = self.weight_n + self.aero.downforce_n(v)
        return coefficient * load * r0 / self.drive.wheel_radius_m

    def resistance_n(self, speed) -> np.ndarray:
        """Drag plus rolling resistance, N."""
        return self.drag_n(speed) + self.rolling_resistance_n(speed)

    def max_brake_force_n(self) -> float:
        """Brake force of all four wheels at full pedal, N."""
        return self.brakes.max_total_torque_nm / self.drive.wheel_radius_m

    def max_load_n(self, top_speed_m_per_s: float) -> float:
        """An upper bound of any one wheel load up to ``top_speed_m_per_s``, N."""
        return 1.05 * (self.weight_n + float(self.aero.downforce_n(top_speed_m_per_s)))

    # -- wheel loads and camber -----------------------------------------------------------
    def corner_states(self, speed, ax, ay) -> dict[str, np.ndarray]:
        """Wheel loads, cambers and body roll at a quasi-steady state, vectorised.

        Parameters
        ----------
        speed : array_like
            Road speed, m/s.
        ax, ay : array_like
            Longitudinal and lateral acceleration of the centre of mass, m/s^2.

        Returns
        -------
        dict
            ``fz_n`` and ``camber_rad`` (car convention) and ``inclination_rad`` (ISO),
            each of shape ``(4, ...)`` in :data:`fsae_mbs.vehicle.CORNERS` order;
            ``roll_rad``; ``travel_m`` of shape ``(2, ...)`` (front, rear).
        """
        v, ax, ay = np.broadcast_arrays(*(np.asarray(x, float) for x in (speed, ax, ay)))
        axle_loads = self._axle_loads(v, ax)
        transfer, roll = self._lateral_transfer(ay, axle_loads)
        static = self.static_axle_loads_n()
        loads, cambers, travels = [], [], []
        for index, axle in enumerate(("front", "rear")):
            summary = self.suspension.axle(axle)
            travel = (axle_loads[index] - static[axle]) / (2.0 * summary.wheel_rate_n_per_m)
            travels.append(travel)
            half = 0.5 * axle_loads[index]
            loads += [half - transfer[index], half + transfer[index]]
            cambers += summary.cambers_rad(travel, roll)
        camber = np.array(cambers)
        # ISO inclination: the car's camber on the right wheels, its opposite on the left
        sign = np.array([-1.0, 1.0, -1.0, 1.0]).reshape((4,) + (1,) * (camber.ndim - 1))
        return {
            "fz_n": np.array(loads),
            "camber_rad": camber,
            "inclination_rad": sign * camber,
            "roll_rad": roll,
            "travel_m": np.array(travels),
        }

    def _axle_loads(self, v, ax) -> tuple[np.ndarray, np.ndarray]:
        """Front and rear axle loads with downforce and longitudinal transfer, N."""
        aero = self.aero
        downforce = aero.downforce_n(v)
        drag = aero.drag_n(v)
        pitch = self.mass_kg * ax * self.cg_height_m + drag * aero.centre_of_pressure_height_m
        static = self.static_axle_loads_n()
        front = static["front"] + aero.centre_of_pressure_front * downforce
        rear = static["rear"] + (1.0 - aero.centre_of_pressure_front) * downforce
        shift = np.clip(pitch / self.wheelbase_m, -rear, front)
        return front - shift, rear + shift

    def _lateral_transfer(self, ay, axle_loads):
        """Load moved to the right wheels of each axle (saturating) and body roll."""
        front, rear = self.suspension.front, self.suspension.rear
        m, length = self.mass_kg, self.wheelbase_m
        share_front = self.front_weight_fraction
        h_axis = front.roll_centre_height_m + (
            rear.roll_centre_height_m - front.roll_centre_height_m
        ) * (self.cg_to_front_m / length)
        moment = m * ay * (self.cg_height_m - h_axis)
        k_front, k_rear = front.roll_stiffness_nm_per_rad, rear.roll_stiffness_nm_per_rad
        k_total = k_front + k_rear
        transfer = []
        for summary, share, stiffness, load in (
            (front, share_front, k_front, axle_loads[0]),
            (rear, 1.0 - share_front, k_rear, axle_loads[1]),
        ):
            geometric = m * ay * share * summary.roll_centre_height_m / summary.track_m
            elastic = stiffness / k_total * moment / summary.track_m
            transfer.append(np.clip(geometric + elastic, -0.5 * load, 0.5 * load))
        return transfer, moment / k_total


def _mounted_tyres(tyre, road_friction: float) -> dict:
    """Corner -> the tyre mounted there (``for_side``), on a road of ``road_friction``.

    Sides that mount the same tyre object share one road-scaled copy (so the envelope
    builds its tables once).
    """
    scaled: dict = {}
    by_side = {}
    for side in ("left", "right"):
        mounted = tyre.for_side(side) if hasattr(tyre, "for_side") else tyre
        if id(mounted) not in scaled:
            scaled[id(mounted)] = _on_road(mounted, road_friction)
        by_side[side] = scaled[id(mounted)]
    return {corner: by_side[corner[1]] for corner in CORNERS}


def _on_road(tyre, road_friction: float):
    if road_friction == 1.0:
        return tyre
    if not hasattr(tyre, "with_road_friction"):
        raise InputError(
            "this tyre has no with_road_friction: use road_friction = 1", key="road_friction"
        )
    return tyre.with_road_friction(road_friction)
