"""Steering compliance and the steering-wheel torque: the laws of the model's rack.

Scalar math, no Exudyn. The rack is a body sliding along the chassis y axis (+ towards the
left) that carries the inner tie-rod points. The driver sets the steering-wheel angle
``theta``; between the wheel and the rack the steering system (column, joints, pinion,
rack mountings) has the torsional stiffness ``k`` at the steering wheel. With the rack
ratio ``p`` (rack travel per steering-wheel angle, m/rad) it acts on the rack travel ``r``
as a linear spring of rate ``k / p^2`` towards ``p theta``: the rack gives way under the
tie-rod forces (compliance understeer). A rigid steering holds ``r = p theta`` exactly.

Either way the element's force ``F`` on the rack's travel coordinate balances the tie-rod
forces on the rack along its axis, and the driver holds the torque ``-p F`` at the steering
wheel (+ steering left, the sign of the steering-wheel angle): the tyres' aligning moments
push the rack back towards straight ahead, and the driver holds against them.
"""

from __future__ import annotations

import math

#: ASSUMED: damping ratio of the rack on the steering system's stiffness (friction and
#: damping of the column and rack, lumped as viscous).
RACK_DAMPING_RATIO = 0.3


def rack_rate_n_per_m(torsional_stiffness_nm_per_rad: float, rack_per_rad: float) -> float:
    """Rate of the steering system at the rack, k / p^2, N/m.

    Parameters
    ----------
    torsional_stiffness_nm_per_rad : float
        k, at the steering wheel, N m/rad.
    rack_per_rad : float
        p, rack travel per steering-wheel angle, m/rad.
    """
    if not (torsional_stiffness_nm_per_rad > 0.0 and rack_per_rad > 0.0):
        raise ValueError("steering stiffness and rack ratio must be > 0")
    return torsional_stiffness_nm_per_rad / rack_per_rad**2


def rack_damping_n_s_per_m(rate_n_per_m: float, rack_mass_kg: float) -> float:
    """Viscous damping of the rack's travel, ``2 zeta sqrt(k m)``, N s/m
    (zeta = :data:`RACK_DAMPING_RATIO`)."""
    return 2.0 * RACK_DAMPING_RATIO * math.sqrt(rate_n_per_m * rack_mass_kg)


def steering_wheel_torque_nm(rack_force: float, rack_per_rad: float) -> float:
    """Torque the driver holds at the steering wheel, N m (+ steering left).

    Parameters
    ----------
    rack_force : float
        Force of the tie rods on the rack along its axis, N (+ towards the left): in the
        model the force of the steering element on the rack's travel coordinate.
    rack_per_rad : float
        Rack travel per steering-wheel angle, m/rad.
    """
    return -rack_per_rad * rack_force


__all__ = [
    "RACK_DAMPING_RATIO",
    "rack_damping_n_s_per_m",
    "rack_rate_n_per_m",
    "steering_wheel_torque_nm",
]
