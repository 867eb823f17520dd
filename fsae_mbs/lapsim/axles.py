"""The axles' forces in a quasi-steady state: the rear wheels' longitudinal split through
the differential, its yaw moment, and the lateral forces that balance it.

Frame: ISO 8855 vehicle axes (``ay`` + left, yaw moments + turning the car left); SI
units. Each rear wheel's force is N at the contact patch, its torque that times the wheel
radius ``r``; the differential's signs are :mod:`fsae_mbs.vehicle.differential`'s.

The differential is the full model's law (``car.differential``; docs/model.md,
Differential), in its steady-state forms: the locking torque it holds against the demand
of a locked axle (:meth:`~fsae_mbs.vehicle.differential.Differential.
held_locking_torque_nm`) and the traction limit (:meth:`~fsae_mbs.vehicle.differential.
Differential.largest_input_torque_nm`).

The locked axle's demand. Both rear wheels turn at one speed, so in a turn of curvature
``ay / v^2`` the left wheel's slip ratio exceeds the right one's by ``dk = t_r ay / v^2``
(the inner wheel covers less ground). On the tyres' slip stiffnesses ``C`` (at zero slip)
the total ``F`` splits as ``F_left = C_l (F + C_r dk) / (C_l + C_r)``, held within the
tyres' limits (a wheel at its limit, the other takes the rest). At small drive in a turn
the inner wheel drives and the outer one brakes; at the traction limit both wheels are at
their limits, the demand ``T_in (l - r) / (2 (l + r))``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from fsae_mbs.lapsim.car import QuasiStaticCar
from fsae_mbs.tyre.backend import NUMPY

#: Speed at which a standstill state (the envelope's first grid node) takes a turn's
#: kinematics, whose curvature ``ay / v^2`` is otherwise unbounded, m/s.
STANDSTILL_M_PER_S = 1e-3


class RearTyres(NamedTuple):
    """The rear tyres at a state, each field a ``(left, right)`` pair of arrays, N.

    Attributes
    ----------
    traction_n, braking_n : tuple
        Largest driving and largest braking force (both >= 0).
    slip_stiffness_n : tuple
        Longitudinal slip stiffness ``dFx / dkappa`` at zero slip.
    """

    traction_n: tuple
    braking_n: tuple
    slip_stiffness_n: tuple

    def scaled(self, factor) -> RearTyres:
        """The limits times ``factor`` (both wheels; the stiffnesses kept)."""
        return RearTyres(
            tuple(x * factor for x in self.traction_n),
            tuple(x * factor for x in self.braking_n),
            self.slip_stiffness_n,
        )


class RearAxle(NamedTuple):
    """The rear axle at a state (:func:`rear_axle`).

    Attributes
    ----------
    left_n, right_n : ndarray
        The rear wheels' longitudinal forces (drive and brakes), N.
    yaw_moment_nm : ndarray
        Their yaw moment about the centre of mass, ``t_r / 2 (F_right - F_left)``, N m.
    use : ndarray, shape (2, ...)
        Each axle's lateral use with that moment (:func:`lateral_use`).
    limits : RearTyres
        The rear tyres' limits within their friction ellipses.
    """

    left_n: np.ndarray
    right_n: np.ndarray
    yaw_moment_nm: np.ndarray
    use: np.ndarray
    limits: RearTyres


def rear_axle(
    car: QuasiStaticCar, speed, ay, input_torque_nm, brake_n, lateral_n, tyres: RearTyres
) -> RearAxle:
    """The rear wheels' forces at a state, each tyre within its friction ellipse.

    A tyre's longitudinal limit is ``peak sqrt(1 - u^2)``, ``u`` the rear axle's lateral
    use, which the split's own yaw moment moves. The locked axle's split
    (:func:`rear_split`) is held within the limits each wheel has when it is the one at
    its limit (:func:`ellipse_limits`); the use and the limits returned are those of the
    split found.

    Parameters
    ----------
    speed, ay : array_like
        Road speed, m/s, and lateral acceleration, m/s^2.
    input_torque_nm, brake_n : array_like
        Torque into the differential, N m, and the rear brakes' force (both wheels, >= 0,
        shared equally), N.
    lateral_n : array_like, shape (4, ...)
        Each tyre's lateral peak in the direction of the turn, N.
    tyres : RearTyres
        The rear tyres' pure-slip peaks and slip stiffnesses.
    """
    total = np.asarray(input_torque_nm, float) / car.drive.wheel_radius_m - brake_n
    at_limit = ellipse_limits(car, ay, total, lateral_n, tyres)
    left, right, moment = rear_split(car, speed, ay, input_torque_nm, brake_n, at_limit)
    use = lateral_use(car, lateral_n, ay, moment)
    limits = tyres.scaled(np.sqrt(np.clip(1.0 - use[1] ** 2, 0.0, 1.0)))
    return RearAxle(left, right, moment, use, limits)


def ellipse_limits(car: QuasiStaticCar, ay, total_n, lateral_n, tyres: RearTyres) -> RearTyres:
    """Each rear wheel's traction and braking limit on its friction ellipse, with the yaw
    moment of that wheel at the limit and the other giving the rest of ``total_n``, N.

    The left wheel's force is ``x = a + b s`` (traction: ``s p_left``; braking:
    ``-s b_left``; the right wheel's at its limit: ``total -+ s p_right``), the moment
    ``t_r / 2 (total - 2 x)`` and so the rear axle's use ``u = c0 + c1 s`` are linear in
    the spare ``s``; ``s^2 + u^2 = 1`` is solved for its larger root (within [0, 1]).
    """
    total = np.asarray(total_n, float)
    capacity = np.maximum(np.asarray(lateral_n[2]) + lateral_n[3], 1e-9)
    # the rear axle's lateral force with the left wheel at x = 0, and its change per N of x
    # (the moment's share ``M / L``, :func:`axle_lateral_forces`)
    track = car.suspension.rear.track_m
    at_zero = axle_lateral_forces(car, ay, 0.5 * track * total)[1] / capacity
    per_newton = -track / (car.wheelbase_m * capacity)
    zero = np.zeros_like(total)

    def spare(offset, slope):
        """``s`` with the left wheel at ``offset + slope s``."""
        c0, c1 = at_zero + per_newton * offset, per_newton * slope
        root = np.sqrt(np.maximum(1.0 + c1 * c1 - c0 * c0, 0.0))
        return np.clip((root - c0 * c1) / (1.0 + c1 * c1), 0.0, 1.0)

    (traction_left, traction_right), (braking_left, braking_right) = tyres[:2]
    return RearTyres(
        (
            traction_left * spare(zero, traction_left),
            traction_right * spare(total, -traction_right),
        ),
        (
            braking_left * spare(zero, -braking_left),
            braking_right * spare(total, braking_right),
        ),
        tyres.slip_stiffness_n,
    )


def rear_split(car: QuasiStaticCar, speed, ay, input_torque_nm, brake_n, tyres: RearTyres):
    """The rear wheels' longitudinal forces in a steady state, and their yaw moment.

    The wheels' total is ``T_in / r - brake_n``, the brakes shared equally. The locked
    axle's split of it (module doc), within ``[-braking, traction]`` of each wheel, asks
    the differential for the locking torque ``r (F_left - F_right) / 2``; it holds that
    up to its capacity (a viscous coupling: ``k dw`` at the kinematic speed difference).
    Beyond, the pack slips and the wheel that demands more gets ``T_in / 2 + C``: at
    small drive in a turn the slower inner wheel (a yaw moment out of the turn), at the
    traction limit the outer one. Driving, each wheel is within its traction limit exactly
    while ``T_in / r`` is within :func:`traction_limit_n`.

    Returns
    -------
    left_n, right_n, yaw_moment_nm : ndarray
        The two forces, N, and their yaw moment ``t_r / 2 (F_right - F_left)``, N m
        (ISO 8855: positive turns the car left).
    """
    radius, track, law = car.drive.wheel_radius_m, car.suspension.rear.track_m, car.differential
    torque = np.asarray(input_torque_nm, float)
    total = torque / radius - np.asarray(brake_n, float)
    (traction_left, traction_right), (braking_left, braking_right) = tyres[:2]
    stiff_left, stiff_right = (np.asarray(c, float) for c in tyres.slip_stiffness_n)
    stiffness = stiff_left + stiff_right
    share = np.divide(
        stiff_left, stiffness, out=np.full(np.shape(stiffness), 0.5), where=stiffness > 0.0
    )
    speed2 = np.maximum(np.square(speed), STANDSTILL_M_PER_S**2)
    locked_left = share * (total + stiff_right * track * np.asarray(ay, float) / speed2)
    low = np.maximum(total - traction_right, -braking_left)
    high = np.minimum(traction_left, total + braking_right)
    locked_left = np.minimum(np.maximum(locked_left, low), high)
    if law.kind == "viscous":
        locking = law.locking_torque_nm(torque, _speed_difference(car, speed, ay))
    else:
        locking = law.held_locking_torque_nm(torque, radius * (locked_left - 0.5 * total))
    half_brake = 0.5 * np.asarray(brake_n, float)
    left, right = (wheel / radius - half_brake for wheel in law.wheel_torques_nm(torque, locking))
    return left, right, 0.5 * track * (right - left)


def traction_limit_n(car: QuasiStaticCar, limit_left_n, limit_right_n, speed, ay):
    """Largest drive force of the rear axle with each wheel within its traction limit, N:
    the differential's ``largest_input_torque_nm`` of the wheels' torque limits, over the
    wheel radius."""
    radius, law = car.drive.wheel_radius_m, car.differential
    speed_difference = _speed_difference(car, speed, ay) if law.kind == "viscous" else 0.0
    torque = law.largest_input_torque_nm(
        radius * limit_left_n, radius * limit_right_n, speed_difference, ops=NUMPY
    )
    return torque / radius


def lateral_use(car: QuasiStaticCar, lateral_n, ay, yaw_moment_nm=0.0):
    """Each axle's lateral force over its capacity, shape (2, ...), with the yaw moment of
    the longitudinal forces (N m) balanced by the axles (:func:`axle_lateral_forces`).

    ``lateral_n``: each tyre's lateral peak, shape (4, ...), N.
    """
    front, rear = axle_lateral_forces(car, ay, yaw_moment_nm)
    use_front = np.abs(front) / np.maximum(lateral_n[0] + lateral_n[1], 1e-9)
    use_rear = np.abs(rear) / np.maximum(lateral_n[2] + lateral_n[3], 1e-9)
    return np.array([use_front, use_rear])


def axle_lateral_forces(car: QuasiStaticCar, ay, yaw_moment_nm=0.0):
    """Front and rear axle lateral forces in steady state, N (ISO 8855, + left).

    Together they give ``m ay``; about the centre of mass they balance the yaw moment of
    the longitudinal forces: ``F_front = (m ay b - M) / L``, ``F_rear = (m ay a + M) / L``
    (``a``, ``b``: centre of mass to the front and rear axle, ``L`` the wheelbase).
    """
    total = car.mass_kg * np.asarray(ay, float)
    front = total * car.front_weight_fraction - np.asarray(yaw_moment_nm) / car.wheelbase_m
    return front, total - front


def _speed_difference(car: QuasiStaticCar, speed, ay):
    """The rear wheels' kinematic speed difference ``w_right - w_left = t_r ay / (v r)``,
    rad/s (rolling freely at the yaw rate ``ay / v``)."""
    speed = np.maximum(np.asarray(speed, float), STANDSTILL_M_PER_S)
    return car.suspension.rear.track_m * np.asarray(ay, float) / (speed * car.drive.wheel_radius_m)
