"""A small vehicle plant to test the drivers without the multibody model.

Dynamic bicycle model (ISO 8855, x forward, y left, z up, SI) with saturating axle tyres
(a Magic-Formula-shaped lateral curve limited by a friction circle), quasi-static
longitudinal load transfer, rear drive through a slipping clutch, a gearbox and an engine
with inertia, and brakes split by a balance. The numbers mirror the reference car
(vehicles/fsae_reference/vehicle.toml: 275 kg, wheelbase 1.55 m, 50/50, overall first-gear
ratio 14.0, launch 6450 rpm) but the model is the tests' own: it is not the package's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from fsae_mbs.drivers.interface import DriverInputs, VehicleState
from fsae_mbs.units import G


@dataclass
class PlantParameters:
    mass_kg: float = 275.0
    yaw_inertia_kg_m2: float = 195.0
    cg_to_front_m: float = 0.775
    cg_to_rear_m: float = 0.775
    cg_height_m: float = 0.25
    track_m: float = 1.125
    friction: float = 1.5
    shape_c: float = 1.3
    stiffness_b_per_rad: float = 30.0
    rear_stiffness_factor: float = 1.15  #: rear axle stiffer: a stable, understeering car
    rear_friction_factor: float = 1.0  #: below 1: a loose rear that lets the car spin
    steering_ratio: float = 0.18
    wheel_radius_m: float = 0.2325
    engine_inertia_kg_m2: float = 0.05
    engine_drag_nm: float = 8.0
    limiter_rpm: float = 11500.0
    idle_rpm: float = 2000.0
    clutch_capacity_nm: float = 90.0
    clutch_slip_rad_per_s: float = 3.0
    overall_ratios: tuple = tuple(1.6 * 3.5 * g for g in (2.5, 1.8, 1.45, 1.22, 1.07, 0.96))
    efficiency: float = 0.8
    brake_torque_nm: float = 2400.0
    brake_balance_front: float = 0.62
    drag_area_m2: float = 1.2
    air_density: float = 1.2

    @property
    def wheelbase_m(self) -> float:
        return self.cg_to_front_m + self.cg_to_rear_m

    def engine_torque_nm(self, rpm: float) -> float:
        """Full-load torque, a smooth hump of 55 N m at 8000 rpm, zero past the limiter."""
        if rpm >= self.limiter_rpm:
            return 0.0
        return max(55.0 * (1.0 - ((rpm - 8000.0) / 9000.0) ** 2), 25.0)


@dataclass
class PlantState:
    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0
    vx: float = 0.0
    vy: float = 0.0
    r: float = 0.0
    engine_rad_per_s: float = 2000.0 * math.pi / 30.0
    distance: float = 0.0
    ax: float = 0.0
    ay: float = 0.0
    gear: int = 1


@dataclass
class Plant:
    p: PlantParameters = field(default_factory=PlantParameters)
    s: PlantState = field(default_factory=PlantState)
    time_s: float = 0.0
    inputs: DriverInputs = DriverInputs()
    fz_n: dict = field(default_factory=dict)

    @classmethod
    def at_speed(cls, speed_m_per_s: float, gear: int = 1, **parameters) -> Plant:
        plant = cls(PlantParameters(**parameters))
        plant.s.vx, plant.s.gear = speed_m_per_s, gear
        wheel = speed_m_per_s / plant.p.wheel_radius_m
        plant.s.engine_rad_per_s = max(
            wheel * plant.p.overall_ratios[gear - 1], 2000 * math.pi / 30
        )
        plant.inputs = DriverInputs(gear=gear)
        plant._loads()
        return plant

    # -- dynamics -----------------------------------------------------------------------

    def step(self, dt: float) -> None:
        p, s, u = self.p, self.s, self.inputs
        s.gear = u.gear
        delta = p.steering_ratio * u.steering_wheel_rad
        fz_f, fz_r = self._axle_loads()
        vx_eff = max(abs(s.vx), 2.0)
        alpha_f = delta - math.atan2(s.vy + p.cg_to_front_m * s.r, vx_eff)
        alpha_r = -math.atan2(s.vy - p.cg_to_rear_m * s.r, vx_eff)
        drive = self._drive_force(dt)
        brake_f, brake_r = self._brake_forces(fz_f, fz_r)
        grip_r = p.friction * fz_r
        fx_r = min(max(drive - brake_r, -grip_r), grip_r)  # np.clip, without its overhead
        fx_f = -brake_f
        fy_f = self._lateral(alpha_f, fz_f, fx_f, 1.0)
        fy_r = self._lateral(alpha_r, p.rear_friction_factor * fz_r, fx_r, p.rear_stiffness_factor)
        aero = 0.5 * p.air_density * p.drag_area_m2 * s.vx * abs(s.vx)
        fx_total = fx_r + fx_f * math.cos(delta) - fy_f * math.sin(delta) - aero
        fy_total = fy_r + fy_f * math.cos(delta) + fx_f * math.sin(delta)
        mz = p.cg_to_front_m * (fy_f * math.cos(delta) + fx_f * math.sin(delta))
        mz -= p.cg_to_rear_m * fy_r
        s.ax, s.ay = fx_total / p.mass_kg, fy_total / p.mass_kg
        if s.vx < 2.0:  # crawling: no lateral dynamics, the tyres stick
            fy_total, mz, s.vy, s.r = 0.0, 0.0, 0.0, s.vx * math.tan(delta) / p.wheelbase_m
            s.ay = s.vx * s.r
        s.vx += dt * (s.ax + s.vy * s.r)
        if s.vx < 0.0 and (u.brake > 0.0 or drive <= 0.0):
            s.vx = 0.0
        if s.vx >= 2.0:
            s.vy += dt * (s.ay - s.vx * s.r)
            s.r += dt * mz / p.yaw_inertia_kg_m2
        c, n = math.cos(s.yaw), math.sin(s.yaw)
        s.x += dt * (s.vx * c - s.vy * n)
        s.y += dt * (s.vx * n + s.vy * c)
        s.yaw += dt * s.r
        s.distance += dt * math.hypot(s.vx, s.vy)
        self.time_s += dt
        self._loads()

    def _axle_loads(self) -> tuple[float, float]:
        p, s = self.p, self.s
        weight, l = p.mass_kg * G, p.wheelbase_m
        transfer = p.mass_kg * s.ax * p.cg_height_m / l
        return weight * p.cg_to_rear_m / l - transfer, weight * p.cg_to_front_m / l + transfer

    def _loads(self) -> None:
        p, s = self.p, self.s
        fz_f, fz_r = self._axle_loads()
        lateral = p.mass_kg * s.ay * p.cg_height_m / p.track_m
        self.fz_n = {
            "fl": 0.5 * fz_f - 0.5 * lateral,
            "fr": 0.5 * fz_f + 0.5 * lateral,
            "rl": 0.5 * fz_r - 0.5 * lateral,
            "rr": 0.5 * fz_r + 0.5 * lateral,
        }

    def _lateral(self, alpha: float, fz: float, fx: float, factor: float) -> float:
        p = self.p
        limit = math.sqrt(max((p.friction * fz) ** 2 - fx * fx, 0.0))
        return limit * math.sin(p.shape_c * math.atan(p.stiffness_b_per_rad * factor * alpha))

    def _drive_force(self, dt: float) -> float:
        p, s, u = self.p, self.s, self.inputs
        rpm = s.engine_rad_per_s * 30.0 / math.pi
        engine = u.throttle * p.engine_torque_nm(rpm) - (1.0 - u.throttle) * p.engine_drag_nm
        if rpm < p.idle_rpm and u.throttle < 0.2:
            engine = p.engine_drag_nm  # idle control
        clutch = 0.0
        if 1 <= s.gear <= len(p.overall_ratios):
            ratio = p.overall_ratios[s.gear - 1]
            input_speed = max(s.vx, 0.0) / p.wheel_radius_m * ratio
            slip = s.engine_rad_per_s - input_speed
            capacity = (1.0 - u.clutch) * p.clutch_capacity_nm
            clutch = capacity * math.tanh(slip / p.clutch_slip_rad_per_s)
        s.engine_rad_per_s += dt * (engine - clutch) / p.engine_inertia_kg_m2
        s.engine_rad_per_s = max(s.engine_rad_per_s, 0.0)
        if clutch == 0.0:
            return 0.0
        ratio = p.overall_ratios[s.gear - 1]
        efficiency = p.efficiency if clutch > 0.0 else 1.0
        return clutch * ratio * efficiency / p.wheel_radius_m

    def _brake_forces(self, fz_f: float, fz_r: float) -> tuple[float, float]:
        """Brake forces per axle, limited by friction; an axle whose brake asks for more
        than the road gives is locked (its wheels stop spinning)."""
        p, s, u = self.p, self.s, self.inputs
        self.locked = {"front": False, "rear": False}
        if s.vx <= 0.0 or u.brake <= 0.0:
            return 0.0, 0.0
        total = u.brake * p.brake_torque_nm / p.wheel_radius_m
        demand = {
            "front": total * p.brake_balance_front,
            "rear": total * (1 - p.brake_balance_front),
        }
        grip = {"front": p.friction * fz_f, "rear": p.friction * fz_r}
        self.locked = {axle: demand[axle] > grip[axle] for axle in demand}
        return min(demand["front"], grip["front"]), min(demand["rear"], grip["rear"])

    def wheel_spin_rad_per_s(self) -> dict[str, float]:
        """Spin speed of each wheel: rolling, or zero on a locked axle."""
        locked = getattr(self, "locked", {"front": False, "rear": False})
        rolling = max(self.s.vx, 0.0) / self.p.wheel_radius_m
        axle = {"f": "front", "r": "rear"}
        return {
            code: 0.0 if locked[axle[code[0]]] else rolling for code in ("fl", "fr", "rl", "rr")
        }

    # -- driver interface ---------------------------------------------------------------

    def vehicle_state(self) -> VehicleState:
        s = self.s
        channels = {f"fz_{code}_n": fz for code, fz in self.fz_n.items()}
        channels["engine_speed_rpm"] = s.engine_rad_per_s * 30.0 / math.pi
        for code, spin in self.wheel_spin_rad_per_s().items():
            channels[f"spin_{code}_rad_per_s"] = spin
        return VehicleState(
            time_s=self.time_s, x_m=s.x, y_m=s.y, yaw_rad=s.yaw, vx_m_per_s=s.vx,
            vy_m_per_s=s.vy, yaw_rate_rad_per_s=s.r, ax_m_per_s2=s.ax, ay_m_per_s2=s.ay,
            distance_m=s.distance, engine_speed_rpm=channels["engine_speed_rpm"],
            gear=s.gear, inputs=self.inputs, channels=channels,
        )  # fmt: skip


def simulate(plant: Plant, driver, end_time_s: float, driver_dt_s: float = 0.01,
             dt_s: float = 0.001) -> dict[str, np.ndarray]:  # fmt: skip
    """Run ``driver`` on ``plant`` until it finishes or ``end_time_s``; returns a trace."""
    keys = ("time_s", "x_m", "y_m", "yaw_rad", "vx_m_per_s", "vy_m_per_s", "yaw_rate_rad_per_s",
            "ay_m_per_s2", "ax_m_per_s2", "distance_m", "engine_speed_rpm", "steering_wheel_rad",
            "throttle", "brake", "clutch", "gear")  # fmt: skip
    trace = {key: [] for key in keys}
    extra: dict[str, list] = {}
    substeps = int(round(driver_dt_s / dt_s))
    while plant.time_s < end_time_s - 1e-9:
        state = plant.vehicle_state()
        plant.inputs = driver.synchronize(state)
        if driver.finished() is not None:
            break
        u = plant.inputs
        row = (state.time_s, state.x_m, state.y_m, state.yaw_rad, state.vx_m_per_s,
               state.vy_m_per_s, state.yaw_rate_rad_per_s, state.ay_m_per_s2, state.ax_m_per_s2,
               state.distance_m, state.engine_speed_rpm, u.steering_wheel_rad, u.throttle,
               u.brake, u.clutch, u.gear)  # fmt: skip
        for key, value in zip(keys, row, strict=True):
            trace[key].append(value)
        for key, value in state.channels.items():
            extra.setdefault(key, []).append(value)
        for _ in range(substeps):
            plant.step(dt_s)
    trace.update(extra)
    return {key: np.asarray(values, dtype=float) for key, values in trace.items()}
