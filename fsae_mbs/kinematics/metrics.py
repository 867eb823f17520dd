"""Kinematic metrics of a wheel from its solved geometry, vectorised over points.

Frame: the *road* frame of each point, ISO 8855 axes (x forward, y left, z up along the
ground normal, m). In a bump or steer sweep it is the chassis frame with the road through
the contact patch (as if the chassis heaved, both wheels alike); in a roll sweep it is the
chassis frame rolled back onto the level road. Heights are measured from the road.

Sign conventions (ISO 8855; ``sigma`` = +1 on the left, -1 on the right, so left and
right wheels of a symmetric car give equal numbers):

- camber: negative when the wheel top leans inboard.
- toe: positive for toe-in (the wheel's front points inboard). Road-wheel angle (steer):
  positive to the left (a yaw of the wheel about +z), on either side.
- caster: positive when the steering axis leans rearward at the top (side view).
- kingpin inclination (KPI): positive when the steering axis top leans inboard (front view).
- scrub radius: positive when the steering axis meets the road inboard of the contact
  patch (along the wheel's lateral axis on the road).
- mechanical trail: positive when the steering axis meets the road ahead of the contact
  patch (along the wheel heading).
- spindle length: distance from the wheel centre to the steering axis at wheel-centre
  height along the wheel's horizontal lateral axis, positive with the axis inboard.
- roll-centre height: above the road, where the front-view lines from each contact
  patch through its instant centre meet (a lone corner uses the mirror image, so its
  line meets the vehicle centre plane). The instant centre is where the traces of the two
  wishbone planes cross in the transverse plane through the contact patch.
- half-track change: outboard movement of the contact patch (chassis frame), positive out.
- wheelbase change: contact-patch movement that lengthens the wheelbase (forward at the
  front axle, rearward at the rear).
- steering axis: the line lca_outer -> uca_outer (the ball joints).
- camber gain ``d camber / d travel`` (deg/mm; negative = gains negative camber in bump);
  bump steer ``d toe / d travel`` (deg/mm; positive = toes in in bump). Wheel travel is
  positive in bump.
- spring motion ratio: coil-over compression per wheel travel (damper / wheel), so the
  wheel rate is ``K_w = K_s MR^2`` (docs/conventions.md, Kinematics signs, on texts that
  call the inverse the motion ratio). Anti-roll motion ratio: the droplink pick-up's
  movement along the droplink per wheel travel.
- roll (ISO 8855) positive rolls the right side down, as in a left turn. Roll camber is
  ``d camber / d roll`` of the outer (right) wheel, road-referenced (positive = the outer
  wheel leans out); roll steer is ``d (mean road-wheel angle) / d roll`` (positive = the
  axle steers left, into a left turn: oversteer at the front, understeer at the rear).
- anti-dive (front, braking), anti-squat (rear, driving) and anti-lift (rear, braking):
  percent of the pitch load transfer the side-view geometry carries; brakes outboard (force
  line from the contact patch), rear drive inboard (line from the wheel centre);
  ``tan(theta) L / h_cg`` times the axle's share of the braking force.
- steering ratio: mean road-wheel angle per steering-wheel angle near centre; Ackermann
  percent: ``100 (d_inner - d_outer) / (d_inner - d_outer,ideal)``.

Contact patch: the lowest point of the wheel (a disc of the design loaded radius in the
wheel plane) on the road.
"""

from __future__ import annotations

import numpy as np

from fsae_mbs.kinematics.solver import cross

DEG = 180.0 / np.pi
MM = 1e3  #: mm per m (output scaling)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def contact_patch(wheel_center: np.ndarray, spin: np.ndarray, radius: float) -> np.ndarray:
    """Lowest point of the wheel disc below a level road normal +z, (n, 3), m."""
    down = _unit(np.array([0.0, 0.0, 1.0]) - spin[:, 2:3] * spin)
    return wheel_center - radius * down


def wheel_angles(spin: np.ndarray, sigma: float) -> dict[str, np.ndarray]:
    """Camber, toe and road-wheel angle, rad, from spin axes (..., 3) in the road frame."""
    camber = -sigma * np.arcsin(np.clip(spin[..., 2], -1.0, 1.0))
    steer = np.arctan2(-spin[..., 0], spin[..., 1])
    return {"camber": camber, "toe": -sigma * steer, "steer": steer}


def steering_axis_metrics(
    lower: np.ndarray,
    upper: np.ndarray,
    wheel_center: np.ndarray,
    spin: np.ndarray,
    contact: np.ndarray,
    sigma: float,
) -> dict[str, np.ndarray]:
    """Caster, KPI (rad), scrub radius, trail, spindle length (m) in the road frame.

    Parameters
    ----------
    lower, upper : ndarray, shape (n, 3)
        Lower and upper ball joints (the steering axis runs lower -> upper).
    wheel_center, spin, contact : ndarray, shape (n, 3)
        Wheel centre, spin axis and contact patch.
    sigma : float
        +1 on the left, -1 on the right.
    """
    k = _unit(upper - lower)
    caster = np.arctan2(-k[:, 0], k[:, 2])
    kpi = np.arctan2(-sigma * k[:, 1], k[:, 2])
    heading = _unit(np.stack([spin[:, 1], -spin[:, 0], np.zeros(len(spin))], axis=1))
    lateral = np.stack([-heading[:, 1], heading[:, 0], np.zeros(len(spin))], axis=1)
    on_road = lower + k * ((contact[:, 2] - lower[:, 2]) / k[:, 2])[:, None]
    at_centre = lower + k * ((wheel_center[:, 2] - lower[:, 2]) / k[:, 2])[:, None]
    return {
        "caster": caster,
        "kpi": kpi,
        "scrub": sigma * np.einsum("ni,ni->n", contact - on_road, lateral),
        "trail": np.einsum("ni,ni->n", on_road - contact, heading),
        "spindle": sigma * np.einsum("ni,ni->n", wheel_center - at_centre, lateral),
    }


def _plane_trace(a: np.ndarray, b: np.ndarray, c: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Homogeneous front-view line (y, z, 1) of the plane through a, b, c at x = ``x``."""
    normal = cross(b - a, c - a)
    offset = np.einsum("ni,ni->n", normal, a) - normal[:, 0] * x
    return np.stack([normal[:, 1], normal[:, 2], -offset], axis=1)


def front_view_line(
    lca: tuple[np.ndarray, np.ndarray, np.ndarray],
    uca: tuple[np.ndarray, np.ndarray, np.ndarray],
    contact: np.ndarray,
) -> np.ndarray:
    """Homogeneous line (n, 3) from the contact patch through the front-view instant centre.

    ``lca`` and ``uca`` are (front, rear, outer) points, each (n, 3). The instant centre
    may lie at infinity (parallel wishbone planes); the line is then parallel to them.
    """
    x = contact[:, 0]
    instant_centre = cross(_plane_trace(*lca, x), _plane_trace(*uca, x))
    patch = np.stack([contact[:, 1], contact[:, 2], np.ones(len(x))], axis=1)
    return cross(patch, instant_centre)


def side_view_line(
    lca: tuple[np.ndarray, np.ndarray, np.ndarray],
    uca: tuple[np.ndarray, np.ndarray, np.ndarray],
    through: np.ndarray,
) -> np.ndarray:
    """Homogeneous side-view line (x, z, 1) from ``through`` (n, 3) to the side-view
    instant centre (wishbone plane traces in the longitudinal plane y = through_y)."""

    def trace(a, b, c):
        normal = cross(b - a, c - a)
        offset = np.einsum("ni,ni->n", normal, a) - normal[:, 1] * through[:, 1]
        return np.stack([normal[:, 0], normal[:, 2], -offset], axis=1)

    instant_centre = cross(trace(*lca), trace(*uca))
    point = np.stack([through[:, 0], through[:, 2], np.ones(len(through))], axis=1)
    return cross(point, instant_centre)


def line_slope_dz_dx(line: np.ndarray) -> np.ndarray:
    """Slope dz/dx of homogeneous lines a x + b z + c = 0 (n, 3)."""
    return -line[:, 0] / line[:, 1]


def intersect(line_a: np.ndarray, line_b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Intersection (first coordinate, second coordinate) of homogeneous 2-D lines."""
    point = cross(line_a, line_b)
    w = point[:, 2]
    w = np.where(np.abs(w) < 1e-300, 1e-300, w)
    return point[:, 0] / w, point[:, 1] / w
