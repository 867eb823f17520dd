"""Steering forces: the rack force from the tie rods and the steering-wheel torque.

Scalar math, no Exudyn. The rack force ``F`` is the sum of the steered tie rods' forces on
the rack along its axis (the chassis y axis, + towards the left). With the rack ratio
``p`` (rack travel per steering-wheel angle, m/rad) and a rigid, frictionless column and
pinion, the driver holds the torque ``-p F`` at the steering wheel (+ steering left, the
sign of the steering-wheel angle): the tyres' aligning moments push the rack back towards
straight ahead, and the driver holds against them.

The steering is rigid: the rack moves with the steering-wheel angle (compliance
understeer is not modelled yet, see docs/model.md).
"""

from __future__ import annotations


def rack_force_n(tierod_forces_n, tierod_directions, rack_axis) -> float:
    """Sum of the tie-rod forces on the rack along the rack axis, N.

    Parameters
    ----------
    tierod_forces_n : sequence of float
        Tension of each steered tie rod, N (+ pulling its ends together).
    tierod_directions : sequence of 3-vectors
        Unit vector of each tie rod from its inner (rack) end to its outer end.
    rack_axis : 3-vector
        Unit rack axis (the chassis y axis).
    """
    total = 0.0
    for force, u in zip(tierod_forces_n, tierod_directions, strict=True):
        total += force * (u[0] * rack_axis[0] + u[1] * rack_axis[1] + u[2] * rack_axis[2])
    return total


def steering_wheel_torque_nm(rack_force: float, rack_per_rad: float) -> float:
    """Torque the driver holds at the steering wheel, N m (+ steering left).

    Parameters
    ----------
    rack_force : float
        :func:`rack_force_n`, N.
    rack_per_rad : float
        Rack travel per steering-wheel angle, m/rad.
    """
    return -rack_per_rad * rack_force


__all__ = ["rack_force_n", "steering_wheel_torque_nm"]
