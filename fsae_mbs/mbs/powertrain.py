"""Engine, clutch, gearbox, differential and brakes: the per-step laws, scalar math.

No Exudyn here: the builder models the rotating parts (crank, differential carrier, wheel
spins) as coordinates joined by regularised dry-friction elements, and the simulation sets
those elements' friction torques and gear ratio from the laws below once per step.
Rotation senses: wheels and carrier positive rolling forward, crank positive running.
SI units (N m, rad/s) inside; rpm only in names that say so.

- Engine: full-load torque map times throttle, minus the drag torque with the throttle
  closed (``T = throttle T_full(n) - (1 - throttle) T_drag``); a rev limiter fades the
  torque to zero over ``LIMITER_BAND_RPM`` below the limiter speed; an idle governor
  keeps the crank at idle. The crank gets the whole engine torque (a free rev is not slowed
  by the driveline's losses).
- Driveline losses: a friction torque on the differential carrier of ``(1 - eta)`` times
  the torque the gearbox passes to it while driving (overrun loses nothing), so that the
  wheels get ``eta`` of the driving torque; its reaction goes to the chassis (housing).
- Clutch: friction capacity ``(1 - pedal) x clutch_capacity`` (pedal 1 = disengaged),
  slipping or locked by the friction element itself; neutral opens it.
- Gearbox: crank speed = overall ratio (primary x gear x final drive) x carrier speed.
- Differential: open kinematics plus, for a limited-slip unit, clutch packs between the
  two rear wheels of capacity ``C = preload + (|T_in| / 2) (B - 1)/(B + 1)``, so that
  while they slip the wheels' torques ``T_in / 2 +- C`` differ by the bias ratio
  ``T_slow / T_fast = B`` (plus the preload): the law of
  :mod:`fsae_mbs.vehicle.differential`, its input torque sensed with a 50 ms lag (ramp
  and pack build-up; an instantaneous update set once per step rings with the engine
  inertia at h = 2 ms); a spool locks them.
- Gear change: the engine torque is cut for the vehicle's ``shift_time_s``; the clutch
  then slips the crank to the new ratio.
- Brakes: first-order lag of the pedal demand; torque per wheel from the full-pedal total
  and the set-up's brake balance.
- Reactions on the chassis: engine crank and carrier spin about the chassis y axis, in the
  wheels' sense (a forward-turning crank, ASSUMED: a motorcycle engine with a primary
  reduction and a two-shaft gearbox turns its crank as the wheels). The chassis takes
  ``-(torque into the wheels) - J_e dw_e/dt - J_d dw_c/dt`` about its y axis (the change
  of the rotors' angular momentum), and the gyroscopic moment ``-Omega x H`` of the
  rotors' spin angular momentum ``H = (J_e w_e + J_d w_c) y`` when the chassis turns at
  ``Omega``: in a left turn (yaw rate +z) the spinning crank rolls the car to the right
  (+x), and the reaction of its acceleration pitches the nose up (-y).
"""

from __future__ import annotations

import bisect
import math

from fsae_mbs.units import RPM

#: Rev limiter: torque fades linearly to zero over this band below the limiter speed.
LIMITER_BAND_RPM = 150.0
#: Idle governor: extra torque per rad/s below idle, N m s/rad (limited to the map).
IDLE_GAIN_NM_S_PER_RAD = 2.0


class EngineLaw:
    """Crank torque of the engine (see the module doc)."""

    def __init__(self, powertrain):
        self.rpm = [float(v) for v in powertrain.torque_curve_rpm]
        self.nm = [float(v) for v in powertrain.torque_curve_nm]
        self.limiter = powertrain.limiter_speed_rpm * RPM
        self.band = LIMITER_BAND_RPM * RPM
        self.idle = powertrain.idle_speed_rpm * RPM
        self.drag = powertrain.engine_drag_torque_nm

    def full_load_nm(self, speed_rad_per_s: float) -> float:
        """Full-load torque at crank speed, N m (map held flat below its first point)."""
        rpm = speed_rad_per_s / RPM
        table, values = self.rpm, self.nm
        if rpm <= table[0]:
            return values[0]
        if rpm >= table[-1]:
            return 0.0 if rpm > table[-1] else values[-1]
        i = bisect.bisect_right(table, rpm)
        s = (rpm - table[i - 1]) / (table[i] - table[i - 1])
        return values[i - 1] + s * (values[i] - values[i - 1])

    def torque_nm(self, speed_rad_per_s: float, throttle: float, cut: bool = False) -> float:
        """Net engine torque on the crank, N m (the driveline's losses are on its wheel side,
        :func:`driveline_loss_nm`)."""
        throttle = 0.0 if cut else min(max(throttle, 0.0), 1.0)
        full = self.full_load_nm(speed_rad_per_s)
        fade = (self.limiter - speed_rad_per_s) / self.band
        fade = 0.0 if fade < 0.0 else (1.0 if fade > 1.0 else fade)
        torque = throttle * full * fade - (1.0 - throttle) * self.drag
        if speed_rad_per_s < self.idle:  # idle governor
            torque = max(torque, min(IDLE_GAIN_NM_S_PER_RAD * (self.idle - speed_rad_per_s), full))
        return torque


class BrakeLaw:
    """Wheel brake torques from the pedal, with the hydraulic lag."""

    def __init__(self, brakes, brake_balance_front: float):
        self.max_front = brakes.max_wheel_torque_nm("front", brake_balance_front)
        self.max_rear = brakes.max_wheel_torque_nm("rear", brake_balance_front)
        self.tau = brakes.time_constant_s
        self.level = 0.0

    def advance(self, pedal: float, dt: float) -> float:
        """Lagged pedal level after ``dt`` (exact first-order step)."""
        pedal = min(max(pedal, 0.0), 1.0)
        if self.tau <= 0.0:
            return pedal
        return pedal + (self.level - pedal) * math.exp(-dt / self.tau)

    def wheel_torques(self, level: float) -> tuple[float, float, float, float]:
        """Brake torque capacity of fl, fr, rl, rr at lagged pedal ``level``, N m."""
        front, rear = self.max_front * level, self.max_rear * level
        return front, front, rear, rear


def clutch_capacity_nm(powertrain, pedal: float, gear: int) -> float:
    """Friction capacity of the clutch at the crank, N m (0 in neutral)."""
    if gear <= 0:
        return 0.0
    engaged = 1.0 - min(max(pedal, 0.0), 1.0)
    return powertrain.clutch_capacity_nm * engaged


def driveline_loss_nm(carrier_torque_nm: float, efficiency: float) -> float:
    """Friction torque of the driveline's losses against the carrier's drive, N m.

    ``(1 - efficiency) T_c`` while the gearbox drives the carrier (``T_c > 0``), so that
    ``efficiency T_c`` reaches the wheels; 0 in overrun (``T_c <= 0``).
    """
    return (1.0 - efficiency) * carrier_torque_nm if carrier_torque_nm > 0.0 else 0.0


def crank_reaction_nm(engine_torque_nm: float, clutch_on_crank_nm: float) -> float:
    """Reaction of the crank's acceleration on the chassis about its y axis, N m.

    ``-J_e dw_e/dt``, with ``J_e dw_e/dt`` the net torque on the crank (engine plus the
    clutch's torque on it): an accelerating forward-turning crank pitches the nose up.
    """
    return -(engine_torque_nm + clutch_on_crank_nm)


def rotor_gyroscopic_moment_nm(chassis_angular_velocity, spin_axis, spin_momentum_n_m_s):
    """Gyroscopic moment of rotors spinning about ``spin_axis`` on the turning chassis, N m.

    ``-Omega x H`` with ``H = spin_momentum x spin_axis``: the moment the rotors' bearings
    put on the chassis when it turns the spin axis (ground-frame vectors).

    Parameters
    ----------
    chassis_angular_velocity : 3-vector
        Omega, rad/s.
    spin_axis : 3-vector
        Unit spin axis (the chassis y axis), positive in the rotors' sense of rotation.
    spin_momentum_n_m_s : float
        ``J_e w_e + J_d w_c``, N m s.
    """
    wx, wy, wz = chassis_angular_velocity
    ax, ay, az = spin_axis
    h = spin_momentum_n_m_s
    return (-h * (wy * az - wz * ay), -h * (wz * ax - wx * az), -h * (wx * ay - wy * ax))


def gear_ratio(powertrain, gear: int) -> float:
    """Crank speed / carrier speed in ``gear`` (neutral: first gear's ratio, clutch open)."""
    gears = len(powertrain.gear_ratios)
    return powertrain.overall_ratio(min(max(gear, 1), gears))
