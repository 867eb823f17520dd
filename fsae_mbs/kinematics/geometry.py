"""Corner geometry at design position, with the set-up's alignment applied.

Frame: the chassis frame (ISO 8855 vehicle axes at design: x forward, y left, z up, m;
the ground at z = 0 at design).

A team sets static camber with shims at the upper ball joint and toe with the tie-rod
length; :func:`design_geometry` does the same. The shim moves the upper ball joint along
the upright's lateral axis (positive outboard, which tilts the wheel top inboard: more
negative camber); the tie rod (toe link at the rear) gets longer or shorter. The upright is
re-assembled with the wheel centre at its design height and both values are solved so that
camber and toe meet the set-up to 1e-9 deg. The push rod is then set to the length that
keeps the rocker at its design angle (as a team restores ride height after an alignment
change), and the anti-roll droplink pick-up on the rocker moves with the set-up's
anti-roll rocker height (see :mod:`fsae_mbs.kinematics` for the anti-roll topology).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from fsae_mbs._frozen import FrozenMap
from fsae_mbs.errors import AssemblyError, InputError
from fsae_mbs.kinematics.metrics import wheel_angles
from fsae_mbs.kinematics.solver import (
    UPRIGHT_LINK_INNER,
    UPRIGHT_LINK_OUTER,
    UPRIGHT_LINKS,
    Drive,
    UprightModel,
    UprightPose,
    design_pose,
    residual_and_jacobian,
    solve_upright,
)

#: Points carried by the upright (they move with the alignment and in every sweep).
UPRIGHT_POINTS = ("lca_outer", "uca_outer", "tierod_outer", "prod_outboard", "wheel_center")
#: Points carried by the rocker.
ROCKER_POINTS = ("prod_inboard", "damper_outboard", "arb_droplink")
ALIGNMENT_TOLERANCE_RAD = 1e-11
SIDE_SIGN = {"left": 1.0, "right": -1.0}  #: +1 where outboard is +y


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


@dataclass(frozen=True)
class CornerGeometry:
    """One corner at design position with the set-up applied.

    Attributes
    ----------
    axle, side : str
        ``"front"``/``"rear"``, ``"left"``/``"right"``.
    points : Mapping[str, ndarray]
        (A read-only dict.) Every hardpoint of the axle's table for this side (single
        points as tabulated), chassis frame, m; upright points after alignment; plus
        ``arb_lever_end``, the droplink's end on the bar lever, the anti-roll rocker
        height from ``arb_bend``.
    spin_axis : ndarray, shape (3,)
        Unit wheel spin axis, pointing to +y (left) on both sides.
    link_lengths : Mapping[str, float]
        (A read-only dict.) lca_front, lca_rear, uca_front, uca_rear, tierod, pushrod, droplink, m.
    loaded_radius_m : float
        Wheel centre to ground, measured in the wheel plane, at design, m.
    camber_shim_m : float
        Shim added at the upper ball joint, m (positive moves the joint outboard on the
        upright: negative camber).
    tierod_length_change_m : float
        Tie-rod (toe-link) length minus its tabulated length, m.
    spring_length_m : float
        Coil-over length (damper_outboard to damper_inboard) at design, m.
    """

    axle: str
    side: str
    points: Mapping[str, np.ndarray]
    spin_axis: np.ndarray
    link_lengths: Mapping[str, float]
    loaded_radius_m: float
    camber_shim_m: float = 0.0
    tierod_length_change_m: float = 0.0
    spring_length_m: float = 0.0

    @property
    def side_sign(self) -> float:
        """+1 on the left (outboard = +y), -1 on the right."""
        return SIDE_SIGN[self.side]

    def upright_model(self) -> UprightModel:
        """The upright solver's data (design pose: rotation identity at this geometry)."""
        wc = self.points["wheel_center"]
        return UprightModel(
            local=np.array([self.points[name] - wc for name in UPRIGHT_LINK_OUTER]),
            inner=np.array([self.points[name] for name in UPRIGHT_LINK_INNER]),
            lengths=np.array([self.link_lengths[name] for name in UPRIGHT_LINKS]),
            wheel_center=wc.copy(),
            spin_axis=self.spin_axis.copy(),
            loaded_radius=self.loaded_radius_m,
        )


def camber_and_toe(spin_axis: np.ndarray, side_sign: float) -> tuple[np.ndarray, np.ndarray]:
    """ISO 8855 camber and toe, rad, of spin axes (..., 3) pointing to +y, level ground.

    Camber is negative when the wheel top leans inboard; toe is positive for toe-in
    (:func:`fsae_mbs.kinematics.metrics.wheel_angles`).
    """
    angles = wheel_angles(np.asarray(spin_axis), side_sign)
    return angles["camber"], angles["toe"]


def design_geometry(vehicle, axle: str, side: str) -> CornerGeometry:
    """The corner at design position with the vehicle's set-up applied.

    Parameters
    ----------
    vehicle : Vehicle
    axle : {"front", "rear"}
    side : {"left", "right"}

    Raises
    ------
    InputError
        For an unknown axle or side, or a spin axis not along y at the tabulated design.
    AssemblyError
        If the alignment cannot be reached (camber shim or tie rod would not assemble).
    """
    if axle not in ("front", "rear"):
        raise InputError(f"unknown axle '{axle}' (front or rear)", key="axle")
    if side not in SIDE_SIGN:
        raise InputError(f"unknown side '{side}' (left or right)", key="side")
    suspension = vehicle.axle(axle)
    settings = vehicle.setup.axle(axle)
    raw = suspension.points(side)
    sign = SIDE_SIGN[side]
    lengths = {
        name: float(np.linalg.norm(raw[outer] - raw[inner]))
        for name, outer, inner in zip(
            UPRIGHT_LINKS, UPRIGHT_LINK_OUTER, UPRIGHT_LINK_INNER, strict=True
        )
    }
    shim, dl, pose = _align(raw, lengths, sign, settings.static_camber_rad, settings.static_toe_rad)
    points = {name: value.copy() for name, value in raw.items()}
    wc0 = raw["wheel_center"]
    for name in UPRIGHT_POINTS:
        local = raw[name] - wc0
        if name == "uca_outer":
            local = local + np.array([0.0, sign * shim, 0.0])
        points[name] = pose.p[0] + pose.R[0] @ local
    spin = pose.R[0] @ np.array([0.0, 1.0, 0.0])
    lengths["tierod"] += dl
    lengths["pushrod"] = float(np.linalg.norm(points["prod_outboard"] - points["prod_inboard"]))
    _place_arb_lever(points, settings.arb_rocker_lever_m)
    lengths["droplink"] = float(np.linalg.norm(points["arb_droplink"] - points["arb_lever_end"]))
    radius = float(points["wheel_center"][2] / np.sqrt(1.0 - spin[2] ** 2))
    for value in points.values():
        value.setflags(write=False)
    spin.setflags(write=False)
    return CornerGeometry(
        axle=axle,
        side=side,
        points=FrozenMap(points),
        spin_axis=spin,
        link_lengths=FrozenMap(lengths),
        loaded_radius_m=radius,
        camber_shim_m=shim,
        tierod_length_change_m=dl,
        spring_length_m=float(np.linalg.norm(points["damper_outboard"] - points["damper_inboard"])),
    )


def _upright(raw, lengths, sign, shim, dl) -> UprightModel:
    wc = raw["wheel_center"]
    local = np.array([raw[name] - wc for name in UPRIGHT_LINK_OUTER])
    local[2:4, 1] += sign * shim
    lengths_array = np.array([lengths[name] for name in UPRIGHT_LINKS])
    lengths_array[4] += dl
    return UprightModel(
        local=local,
        inner=np.array([raw[name] for name in UPRIGHT_LINK_INNER]),
        lengths=lengths_array,
        wheel_center=wc.copy(),
        spin_axis=np.array([0.0, 1.0, 0.0]),
        loaded_radius=float(wc[2]),
    )


def _assemble(model: UprightModel, sign: float, guess=None):
    """Camber and toe, rad, and the pose of the upright ``model`` at its design height
    (Newton from ``guess``, a nearby pose, or from design)."""
    drive = Drive("height", height=np.array([model.wheel_center[2]]))
    start = design_pose(model, 1) if guess is None else UprightPose(guess.p.copy(), guess.R.copy())
    pose = solve_upright(model, drive, np.zeros(1), guess=start)
    camber, toe = camber_and_toe(pose.R[0] @ model.spin_axis, sign)
    return np.array([float(camber), float(toe)]), pose


def _alignment_jacobian(model: UprightModel, pose: UprightPose, sign: float, angles):
    """d(camber, toe)/d(shim, tie-rod change), rad/m, at an assembled pose.

    Implicit differentiation of the upright's equations ``F(q; shim, dl) = 0``:
    ``dq = -J^-1 dF/d(shim, dl)``. The shim moves both upper-arm ends (links 2 and 3)
    along the upright's own y by ``sign``; the tie-rod change lengthens link 4 (row
    ``(|d|^2 - L^2) / (2 L)``, so ``d row / d L = -(|d|^2 + L^2) / (2 L^2)``). The
    rotation part ``dw`` turns the spin axis by ``dw x spin``, and the angles follow
    from it by a difference of their closed form (``angles``: camber and toe at
    ``pose``).
    """
    inner = model.inner[None]
    drive = Drive("height", height=pose.p[:, 2])
    _, jac = residual_and_jacobian(model, pose, inner, drive)
    rotation = pose.R[0]
    d = pose.p[0] + model.local @ rotation.T - model.inner  # (5, 3) link vectors
    lengths = model.lengths
    along_upright_y = rotation @ np.array([0.0, sign, 0.0])
    d_equations = np.zeros((6, 2))
    d_equations[2:4, 0] = d[2:4] @ along_upright_y / lengths[2:4]
    d_equations[4, 1] = -(d[4] @ d[4] + lengths[4] ** 2) / (2.0 * lengths[4] ** 2)
    dq = -np.linalg.solve(jac[0], d_equations)  # (6, 2): dp, dw per parameter
    spin = rotation @ model.spin_axis
    h = 1e-7
    out = np.empty((2, 2))
    for k in range(2):
        turned = spin + h * np.cross(dq[3:, k], spin)
        out[:, k] = (np.array(camber_and_toe(turned / np.linalg.norm(turned), sign)).ravel()
                     - angles) / h  # fmt: skip
    return out


def _align(raw, lengths, sign, camber_target, toe_target):
    """Shim and tie-rod change that give the set-up's camber and toe (2x2 Newton with the
    implicit Jacobian; each assembly starts from the last pose)."""
    target = np.array([camber_target, toe_target])
    x = np.zeros(2)
    pose = None
    for _ in range(12):
        model = _upright(raw, lengths, sign, *x)
        value, pose = _assemble(model, sign, guess=pose)
        error = value - target
        if np.max(np.abs(error)) < ALIGNMENT_TOLERANCE_RAD:
            return float(x[0]), float(x[1]), pose
        x = x - np.linalg.solve(_alignment_jacobian(model, pose, sign, value), error)
    raise AssemblyError(
        f"static alignment not reached: camber {np.degrees(camber_target):.3f} deg, "
        f"toe {np.degrees(toe_target):.3f} deg (shim {x[0] * 1e3:.2f} mm, tie-rod change "
        f"{x[1] * 1e3:.2f} mm)"
    )


def _place_arb_lever(points: dict, lever_m: float) -> None:
    """Place the end of the bar's lever; the droplink pick-up stays where tabulated.

    The set-up's anti-roll rocker height ``lever_m`` is the length of the bar's lever arm.
    The lever at ``arb_bend`` points the way the rocker's pick-up arm points (its radial
    direction about the bar axis), so for a pick-up at radius ``r`` from the rocker axis
    the lever turns ``r / lever_m`` times the rocker angle (exact to first order when the
    two axes are parallel, as they are here): a longer lever twists the bar less (softer).
    """
    rocker_point, rocker_direction = rocker_axis(points)
    bar_point, bar_direction = bar_axis(points)
    r = points["arb_droplink"] - rocker_point
    r_radial = r - (r @ rocker_direction) * rocker_direction
    lever = r_radial - (r_radial @ bar_direction) * bar_direction
    points["arb_lever_end"] = bar_point + lever_m * _unit(lever)


def rocker_axis(points: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Rocker (bell-crank) pivot: point BC_axis and unit direction BC_axis -> BC_center."""
    return points["BC_axis"].copy(), _unit(points["BC_center"] - points["BC_axis"])


def bar_axis(points: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Anti-roll bar: point arb_bend and unit direction arb_bend -> arb_center."""
    return points["arb_bend"].copy(), _unit(points["arb_center"] - points["arb_bend"])
